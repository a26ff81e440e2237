/* test_ksim_fw: the simulated actuators' firmware rules (sim/kinova_sim/ksim_fw.h)
 * at their boundaries: torque mode only after the whole init, the switch
 * refused when commanded and measured torque differ by more than the switch
 * threshold or when the validation is older than 100 ms, the safety limit
 * enforced with an error report until cleared, the 200 ms fallback to
 * position mode at the current pose, the sensor's sign. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <cmocka.h>

#include "ksim_fw.h"

static RS485_Message msg(unsigned cmd, int addr, float a, float b, float c, float d)
{
    RS485_Message m;
    memset(&m, 0, sizeof m);
    m.Command = (short)cmd;
    m.DestinationAddress = (unsigned char)addr;
    m.u.DataFloat[0] = a;
    m.u.DataFloat[1] = b;
    m.u.DataFloat[2] = c;
    m.u.DataFloat[3] = d;
    return m;
}

static RS485_Message word(unsigned cmd, int addr, unsigned w0, unsigned w1)
{
    RS485_Message m = msg(cmd, addr, 0, 0, 0, 0);
    m.u.DataLong[0] = w0;
    m.u.DataLong[1] = w1;
    return m;
}

static ksim_meas meas(void)
{
    ksim_meas m;
    memset(&m, 0, sizeof m);
    for (int i = 0; i < KSIM_NJ; i++) {
        m.pos_deg[i] = 100.0 + i;
        m.torque[i] = 3.0;      /* what the joint applies now */
    }
    return m;
}

/* one message to joint 0, its last reply */
static RS485_Message send1(ksim_fw *f, RS485_Message in, const ksim_meas *m, int64_t t, int *n)
{
    RS485_Message out[3];
    int k = ksim_fw_handle(f, &in, m, t, out);
    *n = k;
    return out[k > 0 ? k - 1 : 0];
}

static void configure(ksim_fw *f, const ksim_meas *m, int64_t t)
{
    int n;
    RS485_Message r;
    r = send1(f, msg(KSIM_TORQUE_FEEDFORWARD, 0x10, 0.8f, 125, 2, 2), m, t, &n);
    assert_int_equal((unsigned short)r.Command, KSIM_ACK);
    send1(f, msg(KSIM_TORQUE_PARAMS_1, 0x10, 50, 1, 501, 200), m, t, &n);
    send1(f, msg(KSIM_TORQUE_PARAMS_2, 0x10, 5, 5, 1, 0), m, t, &n);
    send1(f, msg(KSIM_TORQUE_LIMITS, 0x10, 4, 0.02f, 0, 0), m, t, &n);
    r = send1(f, msg(KSIM_TORQUE_SAFETY, 0x10, 40, 1, 0, 0), m, t, &n);
    assert_int_equal((unsigned short)r.Command, KSIM_ACK);
    assert_int_equal(r.u.DataLong[0], KSIM_TORQUE_SAFETY);
}

static unsigned switch_to(ksim_fw *f, unsigned mode, const ksim_meas *m, int64_t t)
{
    int n;
    RS485_Message r = send1(f, word(KSIM_SWITCH_MODE_REQUEST, 0x10, mode, 0), m, t, &n);
    assert_int_equal((unsigned short)r.Command, KSIM_SWITCH_MODE_REPLY);
    return r.u.DataLong[0];
}

static void test_refused_without_init(void **st)
{
    ksim_meas m = meas();
    ksim_fw f;
    int n;
    (void)st;
    ksim_fw_init(&f, &m);
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 3.0f, 0), &m, 1000, &n);
    assert_int_equal(switch_to(&f, 1, &m, 2000), 0);          /* no configuration */
    configure(&f, &m, 3000);
    assert_int_equal(switch_to(&f, 1, &m, 4000), 0);          /* the validation came before the init */
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 3.0f, 0), &m, 5000, &n);
    assert_int_equal(switch_to(&f, 1, &m, 6000), 257);
}

static void test_switch_rules(void **st)
{
    ksim_meas m = meas();
    ksim_fw f;
    int n;
    (void)st;
    ksim_fw_init(&f, &m);
    configure(&f, &m, 0);
    /* measured 3.0, commanded 8.5: 5.5 apart > threshold 5 -> refused */
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 8.5f, 0), &m, 1000, &n);
    assert_int_equal(switch_to(&f, 1, &m, 2000), 0);
    /* 7.5: 4.5 apart -> switched (257) */
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 7.5f, 0), &m, 3000, &n);
    assert_int_equal(switch_to(&f, 1, &m, 4000), 257);
    assert_int_equal(f.j[0].mode, KSIM_MODE_TORQUE);
    /* back to position: 1, and the next torque mode needs the init again */
    assert_int_equal(switch_to(&f, 0, &m, 5000), 1);
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 3.0f, 0), &m, 6000, &n);
    assert_int_equal(switch_to(&f, 1, &m, 7000), 0);
    /* a validation older than 100 ms does not count */
    configure(&f, &m, 8000);
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 3.0f, 0), &m, 9000, &n);
    assert_int_equal(switch_to(&f, 1, &m, 9000 + KSIM_VALIDATION_AGE_US + 1), 0);
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 3.0f, 0), &m, 200000, &n);
    assert_int_equal(switch_to(&f, 1, &m, 200000 + KSIM_VALIDATION_AGE_US), 257);
}

static void test_limit_error_clear(void **st)
{
    ksim_meas m = meas();
    ksim_fw f;
    double tau[KSIM_NJ], bias[KSIM_NJ] = { 0 }, hw[KSIM_NJ] = { 40, 80, 40, 20, 20, 20 };
    RS485_Message out[3];
    RS485_Message in;
    int n;
    (void)st;
    ksim_fw_init(&f, &m);
    configure(&f, &m, 0);
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 3.0f, 0), &m, 1000, &n);
    assert_int_equal(switch_to(&f, 1, &m, 2000), 257);
    /* 55 N.m on a joint limited to 40: applied 40, error 9 reported before the reply */
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 55.0f, 0), &m, 3000, &n);
    ksim_fw_torques(&f, &m, bias, hw, 3500, tau);
    assert_true(tau[0] == 40.0);
    in = msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 1.0f, 0);
    n = ksim_fw_handle(&f, &in, &m, 4000, out);
    assert_int_equal(n, 2);
    assert_int_equal((unsigned short)out[0].Command, KSIM_REPORT_ERROR);
    assert_int_equal(out[0].u.DataLong[1], KSIM_ERR_TORQUE);
    assert_int_equal((unsigned short)out[1].Command, KSIM_SEND_ALL_VALUES_1);
    /* a clear with the reported flags ends the reports */
    in = word(KSIM_CLEAR_FAULT_FLAG, 0x10, 0, out[0].u.DataLong[0]);
    n = ksim_fw_handle(&f, &in, &m, 5000, out);
    assert_int_equal(n, 1);
    assert_int_equal((unsigned short)out[0].Command, KSIM_ACK);
    in = msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 1.0f, 0);
    assert_int_equal(ksim_fw_handle(&f, &in, &m, 6000, out), 1);
}

static void test_timeout_and_sign(void **st)
{
    ksim_meas m = meas();
    ksim_fw f;
    double tau[KSIM_NJ], bias[KSIM_NJ] = { 0 }, hw[KSIM_NJ] = { 40, 80, 40, 20, 20, 20 };
    RS485_Message r;
    int n;
    (void)st;
    ksim_fw_init(&f, &m);
    configure(&f, &m, 0);
    r = send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 3.0f, 0), &m, 1000, &n);
    assert_true(r.u.DataFloat[3] == -3.0f);   /* the sensor reads -torque */
    assert_int_equal(switch_to(&f, 1, &m, 2000), 257);
    send1(&f, msg(KSIM_POSITION_AND_TORQUE, 0x10, 100, 0, 2.0f, 0), &m, 10000, &n);
    ksim_fw_torques(&f, &m, bias, hw, 10000 + KSIM_TORQUE_TIMEOUT_US - 1, tau);
    assert_int_equal(f.j[0].mode, KSIM_MODE_TORQUE);
    assert_true(tau[0] == 2.0);
    m.pos_deg[0] = 107.0;   /* it moved meanwhile */
    ksim_fw_torques(&f, &m, bias, hw, 10000 + KSIM_TORQUE_TIMEOUT_US, tau);
    assert_int_equal(f.j[0].mode, KSIM_MODE_POSITION);
    assert_true(f.j[0].target_deg == 107.0);        /* held where it is */
    assert_true(fabs(tau[0]) < 1e-12);              /* no error, no velocity, no bias */
    {
        int seen = 0;
        for (int k = 0; k < f.nev; k++)
            seen |= f.ev[k].kind == KSIM_EV_TIMEOUT && f.ev[k].joint == 0 && f.ev[k].last_torque_us == 10000;
        assert_true(seen);
    }
    f.sign_flip = 1;
    r = send1(&f, msg(KSIM_GET_ACTUALPOSITION, 0x10, 0, 0, 0, 0), &m, 300000, &n);
    assert_true(r.u.DataFloat[3] == 3.0f);
    /* a position command moves the target; the loop pulls towards it */
    send1(&f, msg(KSIM_POSITION_COMMAND, 0x10, 110, 110, 0, 0), &m, 300000, &n);
    ksim_fw_torques(&f, &m, bias, hw, 300001, tau);
    assert_true(tau[0] > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refused_without_init),
        cmocka_unit_test(test_switch_rules),
        cmocka_unit_test(test_limit_error_clear),
        cmocka_unit_test(test_timeout_and_sign),
    };
    return cmocka_run_group_tests_name("ksim_fw", tests, NULL, NULL);
}
