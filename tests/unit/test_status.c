/* armctl_strerror names every status and never returns NULL. The codes come
 * from the one list (ARMCTL_STATUS_LIST in armctl/xmacro.h), so a status
 * added later is checked without touching this test. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>
#include "armctl/status.h"

typedef struct status_row {
    int code;
    const char *name;   /* "ARMCTL_EINVAL" */
} status_row;

#define ROW(name, value, text) {ARMCTL_##name, "ARMCTL_" #name},
static const status_row ROWS[] = { ARMCTL_STATUS_LIST(ROW) };
#undef ROW
#define NROWS ((int)(sizeof ROWS / sizeof ROWS[0]))

static void test_names(void **state)
{
    (void)state;
    assert_true(strncmp(armctl_strerror(ARMCTL_OK), "ARMCTL_OK", 9) == 0);
    assert_true(strncmp(armctl_strerror(ARMCTL_EINVAL), "ARMCTL_EINVAL", 13) == 0);
    assert_true(strncmp(armctl_strerror(ARMCTL_ESTATE), "ARMCTL_ESTATE", 13) == 0);
    assert_non_null(armctl_strerror(12345));
    assert_true(NROWS >= 10);
    for (int i = 0; i < NROWS; i++) {
        const char *s = armctl_strerror(ROWS[i].code);
        const size_t n = strlen(ROWS[i].name);
        assert_non_null(s);
        assert_null(strstr(s, "unknown"));
        /* its own name, then ": " and a text */
        assert_true(strncmp(s, ROWS[i].name, n) == 0 && s[n] == ':' && s[n + 1] == ' ' && s[n + 2]);
        /* OK first, then -1, -2, ... with no gap (so `rc < 0` is every failure) */
        assert_int_equal(ROWS[i].code, -i);
    }
    assert_non_null(strstr(armctl_strerror(ROWS[NROWS - 1].code - 1), "unknown"));
    assert_non_null(strstr(armctl_strerror(1), "unknown"));
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_names) };
    return cmocka_run_group_tests_name("status", tests, NULL, NULL);
}
