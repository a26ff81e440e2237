/* test_jaco2_proto: every message jaco2d sends, byte for byte, against
 * packets written out literally here from the reference's values
 * (abr_control.md §4.5: command codes, addresses 0x10-0x15 / 0x16-0x18, the
 * init parameters, TORQUE_KP [1000 1500 1000 1750 1750 1750], damping 0,
 * control mode 1, max torque [40 80 40 20 20 20]); floats are IEEE binary32
 * little-endian (0.8f = cd cc 4c 3f, ...), never computed from the driver's
 * constants. Then the reply side: sorting (first reply per joint, duplicates,
 * unknown addresses, error reports, corrupted values), q wrapping, the
 * measured-torque sign. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <cmocka.h>

#include "jaco2_proto.h"

typedef unsigned char row[20];

static void expect_rows(const j2_msg *m, const row *want, int n)
{
    for (int k = 0; k < n; k++) {
        const unsigned char *got = (const unsigned char *)&m[k];
        for (int b = 0; b < 20; b++)
            if (got[b] != want[k][b])
                fail_msg("message %d byte %d: got 0x%02x, want 0x%02x", k, b, got[b], want[k][b]);
    }
}

static void test_size(void **st)
{
    (void)st;
    assert_int_equal(sizeof(j2_msg), 20);
    assert_int_equal(offsetof(j2_msg, source), 2);
    assert_int_equal(offsetof(j2_msg, dest), 3);
    assert_int_equal(offsetof(j2_msg, data), 4);
}

static void test_get_position(void **st)
{
    static const row want[6] = {
        { 0x01, 0x00, 0x00, 0x10, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x01, 0x00, 0x00, 0x11, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x01, 0x00, 0x00, 0x12, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x01, 0x00, 0x00, 0x13, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x01, 0x00, 0x00, 0x14, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x01, 0x00, 0x00, 0x15, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
    };
    j2_msg m[6];
    (void)st;
    j2_build_get_position(m);
    expect_rows(m, want, 6);
}

static void test_switch_mode(void **st)
{
    static const row pos[6] = {
        { 0x03, 0x02, 0x00, 0x10, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x11, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x12, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x13, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x14, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x15, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
    };
    static const row torque[6] = {
        { 0x03, 0x02, 0x00, 0x10, 1,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x11, 1,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x12, 1,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x13, 1,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x14, 1,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x03, 0x02, 0x00, 0x15, 1,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
    };
    j2_msg m[6];
    (void)st;
    j2_build_switch_mode(m, 0);
    expect_rows(m, pos, 6);
    j2_build_switch_mode(m, 1);
    expect_rows(m, torque, 6);
}

/* step 2: 0x0213, [0.8, 125.0, 2.0, 2.0] */
static void test_feedforward(void **st)
{
#define FF(a) { 0x13, 0x02, 0x00, a, 0xcd,0xcc,0x4c,0x3f, 0x00,0x00,0xfa,0x42, 0x00,0x00,0x00,0x40, 0x00,0x00,0x00,0x40 }
    static const row want[6] = { FF(0x10), FF(0x11), FF(0x12), FF(0x13), FF(0x14), FF(0x15) };
#undef FF
    j2_msg m[6];
    (void)st;
    j2_build_feedforward(m);
    expect_rows(m, want, 6);
}

/* step 3: 0x0214, [50.0, 1.0, 501.0, 200.0] */
static void test_params1(void **st)
{
#define P1(a) { 0x14, 0x02, 0x00, a, 0x00,0x00,0x48,0x42, 0x00,0x00,0x80,0x3f, 0x00,0x80,0xfa,0x43, 0x00,0x00,0x48,0x43 }
    static const row want[6] = { P1(0x10), P1(0x11), P1(0x12), P1(0x13), P1(0x14), P1(0x15) };
#undef P1
    j2_msg m[6];
    (void)st;
    j2_build_params1(m);
    expect_rows(m, want, 6);
}

/* step 4: 0x0215, [5.0, 5.0, 1.0, 0.0] */
static void test_params2(void **st)
{
#define P2(a) { 0x15, 0x02, 0x00, a, 0x00,0x00,0xa0,0x40, 0x00,0x00,0xa0,0x40, 0x00,0x00,0x80,0x3f, 0,0,0,0 }
    static const row want[6] = { P2(0x10), P2(0x11), P2(0x12), P2(0x13), P2(0x14), P2(0x15) };
#undef P2
    j2_msg m[6];
    (void)st;
    j2_build_params2(m);
    expect_rows(m, want, 6);
}

/* step 5: 0x0212, [4.0, 0.02, 0, 0] */
static void test_control_limits(void **st)
{
#define LIM(a) { 0x12, 0x02, 0x00, a, 0x00,0x00,0x80,0x40, 0x0a,0xd7,0xa3,0x3c, 0,0,0,0, 0,0,0,0 }
    static const row want[6] = { LIM(0x10), LIM(0x11), LIM(0x12), LIM(0x13), LIM(0x14), LIM(0x15) };
#undef LIM
    j2_msg m[6];
    (void)st;
    j2_build_control_limits(m);
    expect_rows(m, want, 6);
}

/* step 6: 0x0208, [max torque 40 80 40 20 20 20 N.m, speed factor 1.0, 0, 0] */
static void test_torque_safety(void **st)
{
    static const row want[6] = {
        { 0x08, 0x02, 0x00, 0x10, 0x00,0x00,0x20,0x42, 0x00,0x00,0x80,0x3f, 0,0,0,0, 0,0,0,0 },
        { 0x08, 0x02, 0x00, 0x11, 0x00,0x00,0xa0,0x42, 0x00,0x00,0x80,0x3f, 0,0,0,0, 0,0,0,0 },
        { 0x08, 0x02, 0x00, 0x12, 0x00,0x00,0x20,0x42, 0x00,0x00,0x80,0x3f, 0,0,0,0, 0,0,0,0 },
        { 0x08, 0x02, 0x00, 0x13, 0x00,0x00,0xa0,0x41, 0x00,0x00,0x80,0x3f, 0,0,0,0, 0,0,0,0 },
        { 0x08, 0x02, 0x00, 0x14, 0x00,0x00,0xa0,0x41, 0x00,0x00,0x80,0x3f, 0,0,0,0, 0,0,0,0 },
        { 0x08, 0x02, 0x00, 0x15, 0x00,0x00,0xa0,0x41, 0x00,0x00,0x80,0x3f, 0,0,0,0, 0,0,0,0 },
    };
    j2_msg m[6];
    (void)st;
    j2_build_torque_safety(m);
    expect_rows(m, want, 6);
}

/* the torque loop (and init step 7): 0x0200, [position deg, 0, tau N.m,
 * KP << 16 | 1 << 8 | 0]; KP 1000 -> 00 01 e8 03, 1500 -> 00 01 dc 05,
 * 1750 -> 00 01 d6 06 */
static void test_position_torque(void **st)
{
    static const row want[6] = {
        { 0x00, 0x02, 0x00, 0x10, 0x00,0x00,0x34,0x43, 0,0,0,0, 0x00,0x00,0xc0,0x3f, 0x00,0x01,0xe8,0x03 },
        { 0x00, 0x02, 0x00, 0x11, 0x00,0x00,0xf7,0x42, 0,0,0,0, 0x00,0x00,0x10,0xc0, 0x00,0x01,0xdc,0x05 },
        { 0x00, 0x02, 0x00, 0x12, 0x00,0x00,0xb4,0x42, 0,0,0,0, 0x00,0x00,0x40,0x41, 0x00,0x01,0xe8,0x03 },
        { 0x00, 0x02, 0x00, 0x13, 0x00,0x00,0x00,0x00, 0,0,0,0, 0x00,0x00,0x60,0xc0, 0x00,0x01,0xd6,0x06 },
        { 0x00, 0x02, 0x00, 0x14, 0x00,0x00,0x7c,0x42, 0,0,0,0, 0x00,0x00,0x00,0x00, 0x00,0x01,0xd6,0x06 },
        { 0x00, 0x02, 0x00, 0x15, 0x00,0x00,0x38,0xc1, 0,0,0,0, 0x00,0x00,0x80,0x3f, 0x00,0x01,0xd6,0x06 },
    };
    const float pos[6] = { 180.0f, 123.5f, 90.0f, 0.0f, 63.0f, -11.5f };
    const float tau[6] = { 1.5f, -2.25f, 12.0f, -3.5f, 0.0f, 1.0f };
    j2_msg m[6];
    (void)st;
    j2_build_position_torque(m, pos, tau);
    expect_rows(m, want, 6);
}

/* the clamp to the torque-safety limits happens before the packet: 100 on
 * joint 1 -> 80.0 (00 00 a0 42), -50 on joint 3 -> -20.0 (00 00 a0 c1), 41 on
 * joint 5 -> 20.0 (00 00 a0 41), NaN -> 0 */
static void test_clamp(void **st)
{
    static const unsigned char t80[4] = { 0x00, 0x00, 0xa0, 0x42 }, tm20[4] = { 0x00, 0x00, 0xa0, 0xc1 },
                               t20[4] = { 0x00, 0x00, 0xa0, 0x41 }, t0[4] = { 0, 0, 0, 0 };
    const double tau[6] = { 39.0, 100.0, NAN, -50.0, 20.0, 41.0 };
    float out[6];
    int n = -1;
    j2_msg m[6];
    const float pos[6] = { 0 };
    (void)st;
    j2_clamp_torque(tau, out, &n);
    assert_int_equal(n, 4);
    j2_build_position_torque(m, pos, out);
    assert_memory_equal(m[1].data + 8, t80, 4);
    assert_memory_equal(m[2].data + 8, t0, 4);
    assert_memory_equal(m[3].data + 8, tm20, 4);
    assert_memory_equal(m[5].data + 8, t20, 4);
    assert_true(out[0] == 39.0f && out[4] == 20.0f);
}

/* position mode: 0x0010, target deg in words 0 and 1 */
static void test_position(void **st)
{
    static const row want[6] = {
        { 0x10, 0x00, 0x00, 0x10, 0x00,0x00,0x34,0x43, 0x00,0x00,0x34,0x43, 0,0,0,0, 0,0,0,0 },
        { 0x10, 0x00, 0x00, 0x11, 0x00,0x00,0xf7,0x42, 0x00,0x00,0xf7,0x42, 0,0,0,0, 0,0,0,0 },
        { 0x10, 0x00, 0x00, 0x12, 0x00,0x00,0xb4,0x42, 0x00,0x00,0xb4,0x42, 0,0,0,0, 0,0,0,0 },
        { 0x10, 0x00, 0x00, 0x13, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x10, 0x00, 0x00, 0x14, 0x00,0x00,0x7c,0x42, 0x00,0x00,0x7c,0x42, 0,0,0,0, 0,0,0,0 },
        { 0x10, 0x00, 0x00, 0x15, 0x00,0x00,0x38,0xc1, 0x00,0x00,0x38,0xc1, 0,0,0,0, 0,0,0,0 },
    };
    const float target[6] = { 180.0f, 123.5f, 90.0f, 0.0f, 63.0f, -11.5f };
    j2_msg m[6];
    (void)st;
    j2_build_position(m, target);
    expect_rows(m, want, 6);
}

/* fingers 0x16..0x18: position command and position read; the error clear 0x0033 */
static void test_fingers_and_clear(void **st)
{
    static const row want[5] = {
        { 0x10, 0x00, 0x00, 0x16, 0x00,0x00,0x7c,0x42, 0x00,0x00,0x7c,0x42, 0,0,0,0, 0,0,0,0 },
        { 0x10, 0x00, 0x00, 0x18, 0x00,0x00,0x38,0xc1, 0x00,0x00,0x38,0xc1, 0,0,0,0, 0,0,0,0 },
        { 0x01, 0x00, 0x00, 0x17, 0,0,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },
        { 0x33, 0x00, 0x00, 0x12, 0,0,0,0, 0x00,0x02,0x00,0x00, 0,0,0,0, 0,0,0,0 },
        { 0x33, 0x00, 0x00, 0x15, 0,0,0,0, 0x02,0x00,0x00,0x00, 0,0,0,0, 0,0,0,0 },
    };
    j2_msg m[5];
    (void)st;
    j2_build_finger_position(&m[0], 0, 63.0f);
    j2_build_finger_position(&m[1], 2, -11.5f);
    j2_build_finger_get_position(&m[2], 1);
    j2_build_clear_error(&m[3], 0x12, 0x200);
    j2_build_clear_error(&m[4], 0x15, 0x2);
    expect_rows(m, want, 5);
}

/* ---- replies ---- */
static void put(j2_msg *m, const row r)
{
    memcpy(m, r, 20);
}

static void test_sort_replies(void **st)
{
    /* 0x0015 from every joint: [current 0, pos, vel, -torque] */
    static const row rep[] = {
        { 0x15, 0x00, 0x10, 0x00, 0,0,0,0, 0x00,0x00,0x34,0x43, 0x00,0x00,0xc0,0x3f, 0x00,0x00,0x10,0xc0 },
        { 0x15, 0x00, 0x11, 0x00, 0,0,0,0, 0x00,0x00,0xb4,0x42, 0,0,0,0, 0x00,0x00,0x40,0x41 },
        { 0x15, 0x00, 0x11, 0x00, 0,0,0,0, 0x00,0x00,0x34,0x43, 0,0,0,0, 0,0,0,0 },            /* duplicate */
        { 0x15, 0x00, 0x12, 0x00, 0,0,0,0, 0x00,0x00,0x7c,0x42, 0,0,0,0, 0,0,0,0 },
        { 0x15, 0x00, 0x1f, 0x00, 0,0,0,0, 0x00,0x00,0x7c,0x42, 0,0,0,0, 0,0,0,0 },            /* no such address */
        { 0x30, 0x00, 0x13, 0x00, 0x00,0x02,0,0, 0x09,0,0,0, 0,0,0,0, 0,0,0,0 },              /* error 9 (torque) */
        { 0x15, 0x00, 0x13, 0x00, 0,0,0,0, 0x00,0x00,0xc0,0x7f, 0,0,0,0, 0,0,0,0 },            /* NaN: corrupted */
        { 0x3f, 0x00, 0x14, 0x00, 0x08,0x02,0,0, 0,0,0,0, 0,0,0,0, 0,0,0,0 },                 /* an ack */
        { 0x15, 0x00, 0x14, 0x00, 0,0,0,0, 0x00,0x00,0x38,0xc1, 0,0,0,0, 0,0,0,0 },
        { 0x15, 0x00, 0x15, 0x00, 0,0,0,0, 0x00,0x00,0x00,0x00, 0,0,0,0, 0,0,0,0 },
    };
    j2_msg in[10];
    j2_replies r;
    (void)st;
    for (int k = 0; k < 10; k++)
        put(&in[k], rep[k]);
    j2_sort_replies(in, 10, 0x15, 0, J2_ASK_JOINTS, &r);
    assert_int_equal(r.duplicate, 1);
    assert_int_equal(r.unknown_addr, 1);
    assert_int_equal(r.invalid, 1);
    assert_int_equal(r.other, 1);
    assert_int_equal(r.nerrors, 1);
    assert_int_equal(r.errors[0].addr, 0x13);
    assert_int_equal(r.errors[0].code, 9);
    assert_int_equal(r.errors[0].flags, 0x200);
    assert_int_equal(r.missing, 1);          /* joint 3 sent only garbage */
    assert_false(r.joint[3].got);
    assert_true(r.joint[0].got && r.joint[0].pos_deg == 180.0f && r.joint[0].vel_deg_s == 1.5f &&
                r.joint[0].torque_wire == -2.25f);
    assert_true(r.joint[1].pos_deg == 90.0f);   /* the first of two is kept */
    assert_true(r.joint[4].pos_deg == -11.5f);
    /* joint 0 measured -2.25 on the wire: +2.25 N.m in state_t's sign */
    assert_true(j2_tau_from_wire(r.joint[0].torque_wire) == 2.25);
    assert_true(r.joint[0].feedback);
    /* a switch reply is awaited and taken, but carries no measurement */
    {
        static const row sw = { 0x04, 0x02, 0x12, 0x00, 0x01,0x01,0,0, 0x00,0x00,0x34,0x43, 0,0,0,0, 0,0,0,0 };
        j2_msg one;
        put(&one, sw);
        j2_sort_replies(&one, 1, 0x0204, 0, 0x4u, &r);
        assert_true(r.joint[2].got && !r.joint[2].feedback && r.joint[2].word0 == 257);
        assert_int_equal(r.missing, 0);
    }
    /* joints not asked are not missing; fingers asked are */
    j2_sort_replies(in, 1, 0x15, 0x11, 0x1u | J2_ASK_FINGERS, &r);
    assert_int_equal(r.missing, 3);
}

static void test_units(void **st)
{
    const double pi = 3.14159265358979323846;
    (void)st;
    assert_true(fabs(j2_q_from_deg(180.0) - pi) < 1e-12);
    assert_true(fabs(j2_q_from_deg(-90.0) - 1.5 * pi) < 1e-12);   /* wrapped into [0, 2 pi) */
    assert_true(fabs(j2_q_from_deg(450.0) - 0.5 * pi) < 1e-12);
    assert_true(fabs(j2_q_from_deg(-720.0)) < 1e-12);
    assert_true(j2_q_from_deg(-1e-13) < 2 * pi && j2_q_from_deg(-1e-13) >= 0);
    assert_true(fabs(j2_dq_from_deg_s(-450.0) + 2.5 * pi) < 1e-12);  /* not wrapped */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_size),
        cmocka_unit_test(test_get_position),
        cmocka_unit_test(test_switch_mode),
        cmocka_unit_test(test_feedforward),
        cmocka_unit_test(test_params1),
        cmocka_unit_test(test_params2),
        cmocka_unit_test(test_control_limits),
        cmocka_unit_test(test_torque_safety),
        cmocka_unit_test(test_position_torque),
        cmocka_unit_test(test_clamp),
        cmocka_unit_test(test_position),
        cmocka_unit_test(test_fingers_and_clear),
        cmocka_unit_test(test_sort_replies),
        cmocka_unit_test(test_units),
    };
    return cmocka_run_group_tests_name("jaco2_proto", tests, NULL, NULL);
}
