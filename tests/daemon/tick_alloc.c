/* tick_alloc: an LD_PRELOAD malloc counter for a whole armctld run, counting
 * only on the tick thread (the process's main thread: armctld runs its loop
 * there; LCM's receive thread may allocate, DESIGN.md "Time").
 *
 * tests/support/alloc_count wraps malloc at link time, which sees only calls
 * made from the test's own objects; a daemon run calls liblcm and glib on
 * its tick too, so this interposer replaces the allocator process-wide
 * (forwarding to glibc's __libc_* entry points, which need no dlsym and so
 * no allocation of their own) and also wraps lcm_publish to see ticks: each
 * COMMAND published on the main thread ends one. Allocations between the
 * TICK_ALLOC_SKIP-th COMMAND (default 50, past start-up) and the last COMMAND (the final
 * HOLD) are the ticks' allocations. At exit it writes
 *   commands=N window_commands=W window_allocs=A main_allocs=T
 * to $TICK_ALLOC_OUT. Test support only, never linked into products. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <lcm/lcm.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);
extern void __libc_free(void *);

static long g_main_allocs, g_commands, g_skip = -1, g_at_start = -1, g_at_last = -1, g_start_cmd;

static int on_main(void)
{
    return (pid_t)syscall(SYS_gettid) == getpid();
}

static void count(void)
{
    if (on_main())
        g_main_allocs++;
}

void *malloc(size_t n)
{
    count();
    return __libc_malloc(n);
}

void *calloc(size_t a, size_t b)
{
    count();
    return __libc_calloc(a, b);
}

void *realloc(void *p, size_t n)
{
    count();
    return __libc_realloc(p, n);
}

void *memalign(size_t al, size_t n)
{
    count();
    return __libc_memalign(al, n);
}

void *aligned_alloc(size_t al, size_t n)
{
    count();
    return __libc_memalign(al, n);
}

int posix_memalign(void **out, size_t al, size_t n)
{
    void *p;
    count();
    p = __libc_memalign(al, n);
    if (!p)
        return 12;  /* ENOMEM */
    *out = p;
    return 0;
}

void free(void *p)
{
    __libc_free(p);
}

typedef int (*publish_fn)(lcm_t *, const char *, const void *, unsigned int);

int lcm_publish(lcm_t *lcm, const char *channel, const void *data, unsigned int len)
{
    static publish_fn real;   /* resolved once; test support */
    if (!real)
        *(void **)(&real) = dlsym(RTLD_NEXT, "lcm_publish");
    if (on_main() && strstr(channel, "_COMMAND")) {
        if (g_skip < 0) {
            const char *s = getenv("TICK_ALLOC_SKIP");
            g_skip = s ? atol(s) : 50;
        }
        g_commands++;
        if (g_commands == g_skip) {
            g_at_start = g_main_allocs;
            g_start_cmd = g_commands;
        }
        if (g_commands >= g_skip)
            g_at_last = g_main_allocs;
    }
    return real(lcm, channel, data, len);
}

__attribute__((destructor)) static void report(void)
{
    const char *path = getenv("TICK_ALLOC_OUT");
    FILE *f;
    if (!path)
        return;
    f = fopen(path, "w");
    if (!f)
        return;
    fprintf(f, "commands=%ld window_commands=%ld window_allocs=%ld main_allocs=%ld\n", g_commands,
            g_at_start < 0 ? 0 : g_commands - g_start_cmd, g_at_start < 0 ? -1 : g_at_last - g_at_start,
            g_main_allocs);
    fclose(f);
}
