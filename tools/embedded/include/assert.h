/* assert for the embedded build only (tools/embedded/module.mk puts this
 * folder first on the include path of every cross-compiled file).
 *
 * newlib's assert calls __assert_func, which formats its message with
 * fiprintf: stdio, locale and reentrancy state pulled into a control step.
 * Here a failed assert is __builtin_trap() instead: one UDF instruction,
 * which a Cortex-M takes as a UsageFault (escalated to HardFault), so the
 * fault handler of the application sees the PC of the broken invariant.
 * The checks stay on (NDEBUG would remove them) and cost a compare and a
 * branch each; no file names or expression strings reach the image.
 * core/ keeps including the standard <assert.h>, so the host build is
 * unchanged. NDEBUG still turns them off, as the standard requires. */
#undef assert
#ifdef NDEBUG
#define assert(e) ((void)0)
#else
#define assert(e) ((e) ? (void)0 : __builtin_trap())
#endif
