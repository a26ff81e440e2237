/* armsim_cmd: the COMMAND acceptance rules of lcmtypes/README.md, at their
 * boundaries: newest seq applied, exact duplicates ignored, older seq
 * rejected as order within the watchdog time and accepted as a new daemon
 * session after it, lockstep answers to another state stale, malformed
 * buffers counted by reason; with a key, unauthenticated and replayed
 * COMMANDs rejected as auth before any other rule; allocation-free. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "alloc_count.h"
#include "armsim_cmd.h"

static int enc(unsigned char *buf, long long seq, long long state_seq, int mode, int n, double tau0)
{
    armlcm_command_t c;
    memset(&c, 0, sizeof c);
    c.seq = seq;
    c.state_seq = state_seq;
    c.mode = (int8_t)mode;
    c.n = (int8_t)n;
    c.tau[0] = tau0;
    return armlcm_command_t_encode(buf, 0, 1024, &c);
}

#define OFFER(g, seq, sseq, mode, n, tau0, now, awaited)                                        \
    (len = enc(buf, (seq), (sseq), (mode), (n), (tau0)),                                        \
     armsim_cmd_offer((g), buf, (size_t)len, (now), (awaited)))

static void test_sequence_rules(void **state)
{
    armsim_cmd_gate g;
    unsigned char buf[1024];
    int len;
    const int T = ARMLCM_COMMAND_T_MODE_TORQUE;
    (void)state;
    armsim_cmd_init(&g, 6, 50000);
    alloc_count_reset();
    assert_int_equal(OFFER(&g, 10, 100, T, 6, 1.0, 1000, -1), ARMSIM_CMD_ACCEPTED);
    assert_true(g.newest.tau[0] == 1.0);
    assert_int_equal(OFFER(&g, 11, 101, T, 6, 2.0, 2000, -1), ARMSIM_CMD_ACCEPTED);
    assert_int_equal(OFFER(&g, 11, 101, T, 6, 2.0, 3000, -1), ARMSIM_CMD_DUPLICATE);
    assert_int_equal(g.duplicates, 1);
    assert_int_equal(OFFER(&g, 11, 102, T, 6, 3.0, 3000, -1), ARMSIM_CMD_REJECTED);  /* same seq, other state */
    assert_int_equal(g.last_reason, ARMCTL_MSG_ORDER);
    assert_int_equal(OFFER(&g, 5, 103, T, 6, 3.0, 2000 + 49999, -1), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.rejected[ARMCTL_MSG_ORDER], 2);
    /* a watchdog's silence after the newest valid one: a restarted daemon, seq from 0 */
    assert_int_equal(OFFER(&g, 0, 104, T, 6, 4.0, 2000 + 50000, -1), ARMSIM_CMD_ACCEPTED);
    assert_true(g.newest.seq == 0 && g.newest.tau[0] == 4.0);
    assert_int_equal(OFFER(&g, 1, 105, T, 6, 5.0, 52001, -1), ARMSIM_CMD_ACCEPTED);
    assert_int_equal(g.applied, 4);
    assert_int_equal(alloc_count(), 0);
}

static void test_lockstep_and_malformed(void **state)
{
    armsim_cmd_gate g;
    unsigned char buf[1024];
    int len;
    const int T = ARMLCM_COMMAND_T_MODE_TORQUE;
    (void)state;
    armsim_cmd_init(&g, 2, 50000);
    assert_int_equal(OFFER(&g, 0, 6, T, 2, 0.5, 0, 7), ARMSIM_CMD_REJECTED);   /* answers state 6, not 7 */
    assert_int_equal(g.last_reason, ARMCTL_MSG_STALE);
    assert_int_equal(g.have, 0);
    assert_int_equal(OFFER(&g, 0, 7, ARMLCM_COMMAND_T_MODE_HOLD, 2, NAN, 10, 7), ARMSIM_CMD_ACCEPTED);
    assert_int_equal(OFFER(&g, 1, 8, T, 3, 0.5, 20, 8), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.last_reason, ARMCTL_MSG_JOINT_COUNT);
    assert_int_equal(OFFER(&g, 1, 8, T, 2, INFINITY, 20, 8), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.last_reason, ARMCTL_MSG_NONFINITE);
    assert_int_equal(OFFER(&g, 1, 8, 3, 2, 0.0, 20, 8), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.last_reason, ARMCTL_MSG_INVALID);
    len = enc(buf, 1, 8, T, 2, 0.0);
    assert_int_equal(armsim_cmd_offer(&g, buf, (size_t)len - 1, 20, 8), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.last_reason, ARMCTL_MSG_SIZE);
    buf[0] ^= 1;
    assert_int_equal(armsim_cmd_offer(&g, buf, (size_t)len, 20, 8), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.last_reason, ARMCTL_MSG_FINGERPRINT);
    assert_int_equal(OFFER(&g, 1, 8, T, 2, 0.25, 30, 8), ARMSIM_CMD_ACCEPTED);
    assert_int_equal(g.applied, 2);
    for (int r = ARMCTL_MSG_SIZE; r <= ARMCTL_MSG_ORDER; r++)
        assert_int_equal(g.rejected[r], r == ARMCTL_MSG_RANGE || r == ARMCTL_MSG_ORDER ? 0 : 1);
}

static void test_authenticated(void **state)
{
    static const unsigned char key[ARMCTL_AUTH_KEYBYTES] = { 9, 8, 7 };
    armsim_cmd_gate g;
    armctl_auth daemon, rx, other;
    armlcm_driver_status_t m;
    unsigned char buf[1024], signed_buf[1024];
    unsigned char key2[ARMCTL_AUTH_KEYBYTES] = { 1 };
    int len;
    const int T = ARMLCM_COMMAND_T_MODE_TORQUE;
    (void)state;
    armctl_auth_init(&daemon, key, 0);
    armctl_auth_init(&rx, key, 0);
    armctl_auth_init(&other, key2, 0);
    armsim_cmd_init(&g, 6, 50000);
    armsim_cmd_auth(&g, &rx, "A_COMMAND");
    alloc_count_reset();
    /* unauthenticated: rejected as auth, not applied, not a duplicate later */
    assert_int_equal(OFFER(&g, 10, 100, T, 6, 1.0, 1000, -1), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.last_reason, ARMCTL_MSG_AUTH);
    /* another key, another channel */
    len = enc(buf, 11, 100, T, 6, 1.0);
    armctl_auth_sign(&other, "A_COMMAND", buf, (size_t)len, armctl_auth_now_us());
    assert_int_equal(armsim_cmd_offer(&g, buf, (size_t)len, 1000, -1), ARMSIM_CMD_REJECTED);
    len = enc(buf, 12, 100, T, 6, 1.0);
    armctl_auth_sign(&daemon, "B_COMMAND", buf, (size_t)len, armctl_auth_now_us());
    assert_int_equal(armsim_cmd_offer(&g, buf, (size_t)len, 1000, -1), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.applied, 0);
    /* signed by the daemon: applied; its byte-for-byte replay is auth, not a duplicate */
    len = enc(signed_buf, 13, 100, T, 6, 2.0);
    armctl_auth_sign(&daemon, "A_COMMAND", signed_buf, (size_t)len, armctl_auth_now_us());
    assert_int_equal(armsim_cmd_offer(&g, signed_buf, (size_t)len, 2000, -1), ARMSIM_CMD_ACCEPTED);
    assert_true(g.newest.tau[0] == 2.0 && g.newest_wall_us == 2000);
    assert_int_equal(armsim_cmd_offer(&g, signed_buf, (size_t)len, 3000, -1), ARMSIM_CMD_REJECTED);
    assert_int_equal(g.last_reason, ARMCTL_MSG_AUTH);
    assert_int_equal(g.duplicates, 0);
    /* the daemon's own lockstep re-answer (same seq, re-signed) is the duplicate */
    armctl_auth_sign(&daemon, "A_COMMAND", signed_buf, (size_t)len, armctl_auth_now_us());
    assert_int_equal(armsim_cmd_offer(&g, signed_buf, (size_t)len, 3000, -1), ARMSIM_CMD_DUPLICATE);
    assert_true(g.newest_wall_us == 2000);   /* rejections and duplicates never feed the watchdog */
    assert_int_equal(alloc_count(), 0);
    memset(&m, 0, sizeof m);
    armsim_cmd_status(&g, 4000, &m);
    assert_int_equal(m.rejected_auth, 4);
    assert_int_equal(m.commands_applied, 1);
    assert_int_equal(m.rejected_size + m.rejected_fingerprint + m.rejected_order + m.rejected_stale, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sequence_rules),
        cmocka_unit_test(test_lockstep_and_malformed),
        cmocka_unit_test(test_authenticated),
    };
    return cmocka_run_group_tests_name("armsim_cmd", tests, NULL, NULL);
}
