/* alloc_count: count heap allocations made by code under test, so a test can
 * prove that a path (decoding a message, one control tick) allocates nothing.
 *
 * It works by link-time wrapping (GNU ld --wrap): every reference to malloc,
 * calloc, realloc and free in the objects and static archives of the test
 * binary is redirected to __wrap_malloc etc., which count and forward to the
 * real functions. The trade-off: calls made from inside shared libraries
 * (libc's own strdup, liblcm.so, glib) are NOT seen, because their references
 * were resolved when those libraries were linked. So link the code under
 * test statically (libarmctl.a, libarmlcm.a, object files) - which is how
 * tests link it anyway - and count only what that code calls directly.
 *
 * Usage in a module.mk fragment (variables from tests/support/module.mk):
 *   TEST_OBJS_test_x    += $(ALLOC_COUNT_OBJ)
 *   TEST_LIBS_test_x    += $(ALLOC_COUNT_LDFLAGS)
 * and in the test:
 *   alloc_count_reset();
 *   code_under_test();
 *   assert_int_equal(alloc_count(), 0);
 *
 * The counter is a process-wide atomic-free long: count from one thread only
 * (LCM's receive thread, if any, must be quiet while counting). Not
 * thread-safe by design; it is test support, never linked into products. */
#ifndef ALLOC_COUNT_H
#define ALLOC_COUNT_H

/* Zero the counters. */
void alloc_count_reset(void);
/* Number of malloc + calloc + realloc calls since the last reset. */
long alloc_count(void);
/* Number of free calls (with a non-NULL pointer) since the last reset. */
long alloc_count_frees(void);

#endif
