/* armctl_strerror names every status and never returns NULL. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>
#include "armctl/status.h"

static void test_names(void **state)
{
    (void)state;
    assert_true(strncmp(armctl_strerror(ARMCTL_OK), "ARMCTL_OK", 9) == 0);
    assert_true(strncmp(armctl_strerror(ARMCTL_EINVAL), "ARMCTL_EINVAL", 13) == 0);
    assert_true(strncmp(armctl_strerror(ARMCTL_ESTATE), "ARMCTL_ESTATE", 13) == 0);
    assert_non_null(armctl_strerror(12345));
    for (int s = ARMCTL_EIO; s <= ARMCTL_OK; s++)
        assert_null(strstr(armctl_strerror(s), "unknown"));
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_names) };
    return cmocka_run_group_tests_name("status", tests, NULL, NULL);
}
