/* Stack frames stay within their documented bound.
 *
 * Reads the build's -fstack-usage reports (core/module.mk writes
 * $(BUILD)/core/stack.txt and $(BUILD)/arms/NAME/NAME.stack.txt; their paths
 * come in as STACK_CORE and STACK_ARMS) and fails if a core/src function's
 * frame exceeds la.h's ARMCTL_LA_FRAME_MAX, if any frame is unbounded
 * ("dynamic" without "bounded": a VLA or alloca), or if a generated arm's
 * frame exceeds ARM_FRAME_MAX below. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "armctl/la.h"

/* Generated straight-line code spills many temporaries; at -O2 the largest
 * of the six-joint arms is jaco2_C at about 2.6 KB (ur5_C 2.1 KB). From 7
 * joints on, codegen's staged functions (codegen/staged.py) hold their work
 * array on the stack, 8 bytes x ~45 per joint: the 7-joint iiwa14_Cv is
 * 5.6 KB (a random 16-joint arm's C 13 KB, not shipped). C is not on the OSC
 * tick's path (C.dq comes from osc_terms: 1.1-1.4 KB at 6 joints, 3.4 KB at 7). */
#define ARM_FRAME_MAX 8192

/* Checks one report; returns its line count and the largest frame (and its name) seen. */
static int check_report(const char *path, long bound, long *largest, char *who, size_t whon)
{
    FILE *f = fopen(path, "r");
    if (!f)
        fail_msg("cannot open %s (built by core/module.mk)", path);
    char line[1024];
    int n = 0;
    *largest = 0;
    while (fgets(line, sizeof line, f)) {
        char kind[64], fn[512];
        long bytes;
        if (sscanf(line, "%ld\t%63s\t%511s", &bytes, kind, fn) != 3)
            fail_msg("%s: unreadable line: %s", path, line);
        n++;
        if (strstr(kind, "dynamic") && !strstr(kind, "bounded"))
            fail_msg("%s: %s has an unbounded frame (%s)", path, fn, kind);
        if (bytes > bound)
            fail_msg("%s: %s uses %ld bytes of stack, bound %ld", path, fn, bytes, bound);
        if (bytes > *largest) {
            *largest = bytes;
            snprintf(who, whon, "%s", fn);
        }
    }
    fclose(f);
    return n;
}

static void test_core_frames(void **state)
{
    (void)state;
    long largest;
    char who[512] = "";
    const int n = check_report(STACK_CORE, ARMCTL_LA_FRAME_MAX, &largest, who, sizeof who);
    assert_true(n > 50); /* the report really lists the library */
    printf("core: %d functions, largest frame %ld bytes (%s), bound %d\n", n, largest, who,
           ARMCTL_LA_FRAME_MAX);
    /* the routines that used to hold ~10 KB are in the report and small now */
    FILE *f = fopen(STACK_CORE, "r");
    assert_non_null(f);
    char line[1024];
    int seen = 0;
    while (fgets(line, sizeof line, f)) {
        long bytes;
        char kind[64], fn[512];
        if (sscanf(line, "%ld\t%63s\t%511s", &bytes, kind, fn) == 3 &&
            (!strcmp(fn, "armctl_la_svd") || !strcmp(fn, "armctl_la_pinv"))) {
            assert_true(bytes < 512);
            seen++;
        }
    }
    fclose(f);
    assert_int_equal(seen, 2);
}

static void test_arm_frames(void **state)
{
    (void)state;
    char paths[] = STACK_ARMS;
    int reports = 0;
    for (char *p = strtok(paths, " "); p; p = strtok(NULL, " ")) {
        long largest;
        char who[512] = "";
        const int n = check_report(p, ARM_FRAME_MAX, &largest, who, sizeof who);
        assert_true(n >= 8); /* T J dJ M g C Cdq osc_terms at least */
        printf("%s: largest frame %ld bytes (%s)\n", p, largest, who);
        reports++;
    }
    assert_true(reports >= 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_core_frames),
        cmocka_unit_test(test_arm_frames),
    };
    return cmocka_run_group_tests_name("stack", tests, NULL, NULL);
}
