/* armlcm message types in C: in-process round trips over memq://, decoding
 * allocates nothing, truncated / wrong-fingerprint / over-long buffers are
 * rejected with the right reason, and msg_check rejects malformed values
 * (joint count, NaN/Inf, ranges, enums) with named statuses.
 *
 * Fields are filled generically through lcm-gen's type info (tests/lcm/
 * lcm_fill.c), so every field of every type is exercised. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include <lcm/lcm.h>

#include "alloc_count.h"
#include "lcm_fill.h"
#include "msg_check.h"
#include "armctl/path.h"
#include "msg_decode.h"
#include "armlcm_arm_info_t.h"

#define BUFSZ 8192

/* ---- checked decoders, one signature for table-driven tests ------------ */
typedef int (*decode_fn)(const void *buf, size_t len, void *out, int *reason);
#define ADAPT(NAME, TYPE)                                                          \
    static int dec_##NAME(const void *buf, size_t len, void *out, int *reason)     \
    {                                                                              \
        return armctl_msg_decode_##NAME(buf, len, (TYPE *)out, reason);            \
    }
ADAPT(command, armlcm_command_t)
ADAPT(control, armlcm_control_t)
ADAPT(driver_status, armlcm_driver_status_t)
ADAPT(gains, armlcm_gains_t)
ADAPT(hand, armlcm_hand_t)
ADAPT(obstacles, armlcm_obstacles_t)
ADAPT(path_request, armlcm_path_request_t)
ADAPT(sim_command, armlcm_sim_command_t)
ADAPT(state, armlcm_state_t)
ADAPT(status, armlcm_status_t)
ADAPT(target, armlcm_target_t)

/* Same order as lcmfill_types[] (file names sorted). arm_info_t (strings, only
 * clients decode it) has no checked decoder: NULL. */
static const decode_fn decoders[] = { NULL, dec_command, dec_control, dec_driver_status,
                                      dec_gains, dec_hand, dec_obstacles, dec_path_request,
                                      dec_sim_command, dec_state, dec_status, dec_target };

static void test_type_table(void **state)
{
    (void)state;
    assert_int_equal(lcmfill_ntypes, 12);
    assert_int_equal((int)(sizeof decoders / sizeof decoders[0]), lcmfill_ntypes);
    for (int i = 0; i < lcmfill_ntypes; i++) {
        assert_true(lcmfill_types[i].size <= LCMFILL_MAX_STRUCT);
        /* a checked decoder for every type without strings, and only for those */
        assert_int_equal(decoders[i] == NULL, lcmfill_has_strings(lcmfill_types[i].info()));
    }
    assert_string_equal(lcmfill_types[0].name, "arm_info_t");
    assert_non_null(lcmfill_find("gains_t"));
    assert_null(lcmfill_find("nope_t"));
}

/* ---- alloc_count sees real allocations --------------------------------- */
static void test_alloc_count_counts(void **state)
{
    /* called through volatile pointers so the compiler cannot elide them */
    void *(*volatile m)(size_t) = malloc;
    void *(*volatile c)(size_t, size_t) = calloc;
    void *(*volatile r)(void *, size_t) = realloc;
    void (*volatile f)(void *) = free;
    void *p, *q;
    (void)state;
    alloc_count_reset();
    assert_int_equal(alloc_count(), 0);
    p = m(64);
    assert_int_equal(alloc_count(), 1);
    q = c(4, 16);
    assert_int_equal(alloc_count(), 2);
    p = r(p, 4096);
    assert_int_equal(alloc_count(), 3);
    f(p);
    f(q);
    f(NULL);
    assert_int_equal(alloc_count_frees(), 2);
    alloc_count_reset();
    assert_int_equal(alloc_count(), 0);
    assert_int_equal(alloc_count_frees(), 0);
}

/* Positive control inside libarmlcm.a: lcm-gen's _publish mallocs its buffer,
 * and the counter must see it (so a 0 for decode below means something). */
static void test_alloc_count_sees_generated_publish(void **state)
{
    lcm_t *lc = lcm_create("memq://");
    armlcm_state_t s;
    (void)state;
    assert_non_null(lc);
    memset(&s, 0, sizeof s);
    s.n = 3;
    alloc_count_reset();
    assert_int_equal(armlcm_state_t_publish(lc, "X", &s), 0);
    assert_true(alloc_count() >= 1);
    lcm_destroy(lc);
}

/* ---- encoding and decoding allocate nothing ----------------------------- */
static void test_decode_allocates_nothing(void **state)
{
    unsigned char msg[LCMFILL_MAX_STRUCT], out[LCMFILL_MAX_STRUCT], buf[BUFSZ];
    char why[160];
    (void)state;
    for (int i = 0; i < lcmfill_ntypes; i++) {
        const lcm_type_info_t *ti = lcmfill_types[i].info();
        int len, reason = -1;
        lcmfill_fill(ti, lcmfill_types[i].size, msg, 7u + (unsigned)i);
        alloc_count_reset();
        len = ti->encode(buf, 0, BUFSZ, msg);   /* encoding (publishers: arm_info_t too) */
        assert_true(len > 8);
        assert_int_equal(alloc_count(), 0);

        alloc_count_reset();
        assert_int_equal(ti->decode(buf, 0, len, out), len);        /* lcm-gen's decoder */
        if (!decoders[i]) {
            /* arm_info_t: lcm-gen mallocs its strings (why no process decodes it
             * on a tick); the counter sees it, and cleanup frees them again */
            assert_true(alloc_count() > 0);
            assert_int_equal(lcmfill_compare(ti, out, msg, why, sizeof why), 0);
            ti->decode_cleanup(out);
            assert_int_equal(alloc_count_frees(), alloc_count());
            continue;
        }
        assert_int_equal(alloc_count(), 0);
        assert_int_equal(decoders[i](buf, (size_t)len, out, &reason), ARMCTL_OK);  /* checked */
        assert_int_equal(reason, ARMCTL_MSG_OK);
        assert_int_equal(alloc_count(), 0);
        ti->decode_cleanup(out);                                     /* nothing to free either */
        assert_int_equal(alloc_count(), 0);
        assert_int_equal(alloc_count_frees(), 0);
        assert_int_equal(lcmfill_compare(ti, out, msg, why, sizeof why), 0);
    }
}

/* ---- truncated, over-long and wrong-fingerprint buffers ---------------- */
static void test_bad_buffers_rejected(void **state)
{
    unsigned char msg[LCMFILL_MAX_STRUCT], out[LCMFILL_MAX_STRUCT], buf[BUFSZ], bad[BUFSZ];
    (void)state;
    for (int i = 0; i < lcmfill_ntypes; i++) {
        const lcm_type_info_t *ti = lcmfill_types[i].info();
        int len, reason;
        lcmfill_fill(ti, lcmfill_types[i].size, msg, 11u + (unsigned)i);
        len = ti->encode(buf, 0, BUFSZ, msg);
        assert_true(len > 16 && len < BUFSZ);

        if (!decoders[i]) {
            /* arm_info_t: no checked decoder. lcm-gen's refuses other types'
             * fingerprints before allocating anything (truncation, where it
             * would leak a partly decoded string, is tested in Python,
             * tests/python/test_lcm_types.py, its only reader) */
            for (int b = 0; b < 8; b++) {
                memcpy(bad, buf, (size_t)len);
                bad[b] ^= 0x40;
                assert_true(ti->decode(bad, 0, len, out) < 0);
            }
            continue;
        }
        /* truncated: lcm-gen's decoder and the checked one both refuse */
        {
            const int cuts[] = { 0, 1, 7, 8, 9, len / 2, len - 8, len - 1 };
            for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; k++) {
                if (cuts[k] >= 8)
                    assert_true(ti->decode(buf, 0, cuts[k], out) < 0);
                reason = -1;
                assert_int_equal(decoders[i](buf, (size_t)cuts[k], out, &reason), ARMCTL_EDECODE);
                assert_int_equal(reason, ARMCTL_MSG_SIZE);
            }
        }
        /* one trailing byte: lcm-gen accepts it, the checked decoder does not */
        memcpy(bad, buf, (size_t)len);
        bad[len] = 0x5a;
        assert_int_equal(ti->decode(bad, 0, len + 1, out), len);
        assert_int_equal(decoders[i](bad, (size_t)len + 1, out, &reason), ARMCTL_EDECODE);
        assert_int_equal(reason, ARMCTL_MSG_SIZE);

        /* every fingerprint byte flipped in turn */
        for (int b = 0; b < 8; b++) {
            memcpy(bad, buf, (size_t)len);
            bad[b] ^= 0x40;
            assert_true(ti->decode(bad, 0, len, out) < 0);
            reason = -1;
            assert_int_equal(decoders[i](bad, (size_t)len, out, &reason), ARMCTL_EDECODE);
            assert_int_equal(reason, ARMCTL_MSG_FINGERPRINT);
        }
        /* a valid message of every other type */
        for (int j = 0; j < lcmfill_ntypes; j++) {
            const lcm_type_info_t *tj = lcmfill_types[j].info();
            int lj;
            if (j == i)
                continue;
            lcmfill_fill(tj, lcmfill_types[j].size, msg, 3u);
            lj = tj->encode(bad, 0, BUFSZ, msg);
            assert_true(lj > 8);
            assert_true(ti->decode(bad, 0, lj, out) < 0);
            assert_int_equal(decoders[i](bad, (size_t)lj, out, &reason), ARMCTL_EDECODE);
            assert_int_equal(reason, ARMCTL_MSG_FINGERPRINT);
        }
    }
}

/* ---- in-process round trips over memq:// -------------------------------- */
typedef struct rx {
    unsigned char data[BUFSZ];
    size_t len;
    int count;
} rx;

static void on_raw(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    rx *r = user;
    (void)channel;
    assert_true(rbuf->data_size <= BUFSZ);
    memcpy(r->data, rbuf->data, rbuf->data_size);
    r->len = rbuf->data_size;
    r->count++;
}

static void test_memq_roundtrip_every_type(void **state)
{
    unsigned char msg[LCMFILL_MAX_STRUCT], out[LCMFILL_MAX_STRUCT], buf[BUFSZ];
    char why[160];
    lcm_t *lc = lcm_create("memq://");
    (void)state;
    assert_non_null(lc);
    for (int i = 0; i < lcmfill_ntypes; i++) {
        const lcm_type_info_t *ti = lcmfill_types[i].info();
        rx r;
        int len, reason;
        lcm_subscription_t *sub;
        memset(&r, 0, sizeof r);
        sub = lcm_subscribe(lc, lcmfill_types[i].name, on_raw, &r);
        assert_non_null(sub);
        lcmfill_fill(ti, lcmfill_types[i].size, msg, 100u + (unsigned)i);
        len = ti->encode(buf, 0, BUFSZ, msg);
        assert_int_equal(lcm_publish(lc, lcmfill_types[i].name, buf, (unsigned)len), 0);
        assert_true(lcm_handle_timeout(lc, 1000) > 0);
        assert_int_equal(r.count, 1);
        assert_int_equal((int)r.len, len);
        memset(out, 0xa5, sizeof out);
        if (decoders[i]) {
            assert_int_equal(decoders[i](r.data, r.len, out, &reason), ARMCTL_OK);
        } else {  /* arm_info_t: lcm-gen's decoder (allocates), then its cleanup */
            assert_int_equal(ti->decode(r.data, 0, (int)r.len, out), len);
        }
        if (lcmfill_compare(ti, out, msg, why, sizeof why))
            fail_msg("%s: %s", lcmfill_types[i].name, why);
        if (!decoders[i])
            ti->decode_cleanup(out);
        lcm_unsubscribe(lc, sub);
    }
    lcm_destroy(lc);
}

/* The generated typed subscribe path, for the two loop messages. */
typedef struct typed_rx {
    armlcm_state_t state;
    armlcm_command_t command;
    int nstate, ncommand;
} typed_rx;

static void on_state(const lcm_recv_buf_t *rbuf, const char *ch, const armlcm_state_t *m, void *u)
{
    typed_rx *t = u;
    (void)rbuf; (void)ch;
    t->state = *m;
    t->nstate++;
}

static void on_command(const lcm_recv_buf_t *rbuf, const char *ch, const armlcm_command_t *m, void *u)
{
    typed_rx *t = u;
    (void)rbuf; (void)ch;
    t->command = *m;
    t->ncommand++;
}

static void test_memq_typed_subscribe(void **state)
{
    lcm_t *lc = lcm_create("memq://");
    typed_rx t;
    armlcm_state_t s;
    armlcm_command_t c;
    armlcm_state_t_subscription_t *ssub;
    armlcm_command_t_subscription_t *csub;
    unsigned char buf[BUFSZ];
    int len;
    (void)state;
    assert_non_null(lc);
    memset(&t, 0, sizeof t);
    memset(&s, 0, sizeof s);
    memset(&c, 0, sizeof c);
    /* the typed subscriptions are malloc'ed wrappers that lcm_destroy does not
     * free: unsubscribe them at the end (LeakSanitizer) */
    ssub = armlcm_state_t_subscribe(lc, "ARM_STATE", on_state, &t);
    csub = armlcm_command_t_subscribe(lc, "ARM_COMMAND", on_command, &t);
    assert_non_null(ssub);
    assert_non_null(csub);
    s.utime = 123456789;
    s.seq = 42;
    s.n = 6;
    for (int k = 0; k < 6; k++) {
        s.q[k] = 0.1 * (k + 1) - 0.25;
        s.dq[k] = -0.5 * k;
    }
    s.has_tau = 1;
    s.tau[5] = 3.25;
    c.utime = 123457000;
    c.seq = 7;
    c.state_seq = s.seq;
    c.state_utime = s.utime;
    c.mode = ARMLCM_COMMAND_T_MODE_TORQUE;
    c.n = 6;
    c.tau[0] = -1.5;
    c.tau[5] = 2.0;
    /* encode into a caller buffer + lcm_publish: the daemon's way (no malloc) */
    len = armlcm_state_t_encode(buf, 0, BUFSZ, &s);
    assert_int_equal(len, armlcm_state_t_encoded_size(&s));
    assert_int_equal(lcm_publish(lc, "ARM_STATE", buf, (unsigned)len), 0);
    len = armlcm_command_t_encode(buf, 0, BUFSZ, &c);
    assert_int_equal(lcm_publish(lc, "ARM_COMMAND", buf, (unsigned)len), 0);
    assert_true(lcm_handle_timeout(lc, 1000) > 0);
    assert_true(lcm_handle_timeout(lc, 1000) > 0);
    assert_int_equal(t.nstate, 1);
    assert_int_equal(t.ncommand, 1);
    {
        char why[160];
        if (lcmfill_compare(armlcm_state_t_get_type_info(), &t.state, &s, why, sizeof why))
            fail_msg("state_t: %s", why);
        if (lcmfill_compare(armlcm_command_t_get_type_info(), &t.command, &c, why, sizeof why))
            fail_msg("command_t: %s", why);
    }
    assert_int_equal(t.state.seq, 42);
    assert_true(t.state.q[5] == 0.1 * 6 - 0.25);
    assert_int_equal(t.command.state_seq, 42);
    assert_true(t.command.tau[5] == 2.0);
    assert_int_equal(armlcm_state_t_unsubscribe(lc, ssub), 0);
    assert_int_equal(armlcm_command_t_unsubscribe(lc, csub), 0);
    lcm_destroy(lc);
}

/* ---- msg_check ---------------------------------------------------------- */
/* the checks store their reason through the last argument */
#define CHECK(expr_with_reason, st, why)                        \
    do {                                                        \
        int r_ = -1;                                            \
        int *reason = &r_;                                      \
        assert_int_equal((expr_with_reason), (st));             \
        assert_int_equal(r_, (why));                            \
    } while (0)

static armlcm_state_t good_state(void)
{
    armlcm_state_t s;
    memset(&s, 0, sizeof s);
    s.n = 6;
    for (int k = 0; k < 6; k++)
        s.q[k] = 0.3 * k;
    return s;
}

static void test_check_state(void **state)
{
    armlcm_state_t s = good_state();
    (void)state;
    CHECK(armctl_msg_check_state(&s, 6, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    CHECK(armctl_msg_check_state(&s, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    CHECK(armctl_msg_check_state(&s, 7, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    assert_int_equal(armctl_msg_check_state(&s, 6, NULL), ARMCTL_OK);  /* reason optional */
    {
        const int bad_n[] = { 0, -1, 17, 127, -128 };
        for (size_t k = 0; k < sizeof bad_n / sizeof bad_n[0]; k++) {
            s = good_state();
            s.n = (int8_t)bad_n[k];
            CHECK(armctl_msg_check_state(&s, 0, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
        }
    }
    s = good_state();
    s.n = 16;
    CHECK(armctl_msg_check_state(&s, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    s = good_state();
    s.q[5] = NAN;
    CHECK(armctl_msg_check_state(&s, 6, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    s = good_state();
    s.q[6] = NAN;  /* past n: ignored */
    s.dq[15] = INFINITY;
    CHECK(armctl_msg_check_state(&s, 6, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    s = good_state();
    s.dq[0] = -INFINITY;
    CHECK(armctl_msg_check_state(&s, 6, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    s = good_state();
    s.tau[2] = NAN;  /* has_tau = 0: tau unused */
    CHECK(armctl_msg_check_state(&s, 6, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    s.has_tau = 1;
    CHECK(armctl_msg_check_state(&s, 6, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    s = good_state();
    s.has_tau = 2;
    CHECK(armctl_msg_check_state(&s, 6, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
}

static void test_check_command(void **state)
{
    armlcm_command_t c;
    (void)state;
    memset(&c, 0, sizeof c);
    c.n = 2;
    c.mode = ARMLCM_COMMAND_T_MODE_TORQUE;
    c.tau[1] = -4.0;
    CHECK(armctl_msg_check_command(&c, 2, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.tau[1] = NAN;
    CHECK(armctl_msg_check_command(&c, 2, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    c.mode = ARMLCM_COMMAND_T_MODE_HOLD;  /* tau ignored in HOLD */
    CHECK(armctl_msg_check_command(&c, 2, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.mode = 2;
    CHECK(armctl_msg_check_command(&c, 2, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    c.mode = -1;
    CHECK(armctl_msg_check_command(&c, 2, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    c.mode = ARMLCM_COMMAND_T_MODE_HOLD;
    c.n = 17;
    CHECK(armctl_msg_check_command(&c, 0, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    c.n = 3;
    CHECK(armctl_msg_check_command(&c, 2, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
}

static armlcm_target_t good_task(void)
{
    armlcm_target_t t;
    memset(&t, 0, sizeof t);
    t.kind = ARMLCM_TARGET_T_KIND_TASK;
    t.position[0] = 0.3;
    t.position[2] = 0.5;
    t.orient_repr = ARMLCM_TARGET_T_ORIENT_QUAT;
    t.quat[0] = 0.5;
    t.quat[1] = 0.5;
    t.quat[2] = -0.5;
    t.quat[3] = 0.5;
    for (int k = 0; k < 6; k++)
        t.ctrlr_dof[k] = 1;
    t.ref_frame = ARMLCM_TARGET_T_FRAME_EE;
    t.offset[2] = 0.05;
    return t;
}

static void test_check_target(void **state)
{
    armlcm_target_t t = good_task();
    (void)state;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    t.kind = 0;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    t.kind = 3;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    t = good_task();
    memset(t.ctrlr_dof, 0, sizeof t.ctrlr_dof);
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    t.ctrlr_dof[1] = 2;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    /* position only: no orientation needed, the quaternion is unused */
    t = good_task();
    t.ctrlr_dof[3] = t.ctrlr_dof[4] = t.ctrlr_dof[5] = 0;
    t.orient_repr = ARMLCM_TARGET_T_ORIENT_NONE;
    t.quat[0] = NAN;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    t.ctrlr_dof[5] = 1;  /* orientation DOF without an orientation */
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    t = good_task();
    t.orient_repr = 3;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    t = good_task();
    memset(t.quat, 0, sizeof t.quat);
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    t.quat[0] = 1.0 + 2e-3;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    t.quat[0] = 1.0 + 5e-4;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    t.quat[3] = INFINITY;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    t = good_task();
    t.orient_repr = ARMLCM_TARGET_T_ORIENT_EULER;
    t.euler_axes = ARMLCM_TARGET_T_AXES_RXYZ;
    t.euler[1] = 1.2;
    t.quat[0] = NAN;  /* unused with Euler */
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    t.euler_axes = 24;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    t.euler_axes = -1;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    t.euler_axes = 0;
    t.euler[2] = NAN;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    t = good_task();
    t.ref_frame = 9;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    t.ref_frame = 10;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    CHECK(armctl_msg_check_target(&t, 6, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);  /* frames unknown */
    t.ref_frame = -2;
    CHECK(armctl_msg_check_target(&t, 6, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    t = good_task();
    t.position[1] = NAN;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    t = good_task();
    t.velocity[4] = INFINITY;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    t = good_task();
    t.offset[0] = NAN;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);

    /* joint-space kind: the task half is ignored */
    t = good_task();
    t.kind = ARMLCM_TARGET_T_KIND_JOINT;
    t.position[0] = NAN;
    t.n = 6;
    t.q[5] = 1.0;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    t.n = -3;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    t.n = 5;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    t.n = 6;
    t.dq[2] = NAN;
    CHECK(armctl_msg_check_target(&t, 6, 10, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
}

static armlcm_path_request_t good_path(void)
{
    armlcm_path_request_t p;
    memset(&p, 0, sizeof p);
    p.ctrlr_dof[0] = p.ctrlr_dof[1] = p.ctrlr_dof[2] = 1;
    p.ref_frame = -1;
    p.target_position[0] = 0.3;
    p.target_position[1] = -0.2;
    p.target_position[2] = 0.4;
    p.orient_repr = ARMLCM_PATH_REQUEST_T_ORIENT_NONE;
    p.max_velocity = 1.0;
    p.pos_profile = ARMLCM_PATH_REQUEST_T_POS_LINEAR;
    p.n_sample_points = 10;
    p.vel_profile = ARMLCM_PATH_REQUEST_T_VEL_GAUSSIAN;
    p.acceleration = 1.0;
    p.gauss_n_sigma = 3.0;
    p.dt = 1e-3;
    return p;
}

/* What only the planner's constructors know is checked too, and the
 * profiles armctl_msg_path_profiles builds are the ones asked for. */
static void test_check_path_request_profiles(void **state)
{
    armlcm_path_request_t p = good_path();
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    double out[3];
    (void)state;
    assert_int_equal(armctl_msg_path_profiles(&p, &pos, &vel), ARMCTL_OK);
    assert_int_equal(pos.kind, ARMCTL_PATH_POS_LINEAR);
    assert_int_equal(pos.n_sample_points, 10);
    assert_int_equal(vel.kind, ARMCTL_PATH_VEL_GAUSSIAN);
    assert_true(vel.dt == 1e-3 && vel.acceleration == 1.0 && vel.n_sigma == 3.0);
    p.gauss_n_sigma = 50;   /* > 0, but e^(n^2/2) overflows the ramp shape */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.vel_profile = ARMLCM_PATH_REQUEST_T_VEL_LINEAR;   /* unused by a linear ramp */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    assert_int_equal(armctl_msg_path_profiles(&p, &pos, &vel), ARMCTL_OK);
    assert_int_equal(vel.kind, ARMCTL_PATH_VEL_LINEAR);

    p = good_path();
    p.pos_profile = ARMLCM_PATH_REQUEST_T_POS_SIN_CURVE;
    p.sin_axes[0] = p.sin_axes[2] = 1;
    p.sin_cycles[0] = 1;
    p.sin_cycles[1] = 7;   /* not a sine axis: unused */
    p.sin_cycles[2] = 2;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    assert_int_equal(armctl_msg_path_profiles(&p, &pos, &vel), ARMCTL_OK);
    assert_int_equal(pos.kind, ARMCTL_PATH_POS_SIN);
    assert_true(pos.sin_on[0] && !pos.sin_on[1] && pos.sin_on[2]);
    assert_int_equal(armctl_path_pos_step(&pos, 0.25, out), ARMCTL_OK);
    assert_true(out[1] == 0.25);   /* y follows t; x is sin(pi/8), z sin(5 pi/8) */
    assert_true(fabs(out[0] - sin(3.14159265358979323846 / 8)) < 1e-15);
    assert_true(fabs(out[2] - sin(5 * 3.14159265358979323846 / 8)) < 1e-15);
    p.sin_cycles[2] = 1.5;   /* step(1) != 1 */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);

    p = good_path();
    p.pos_profile = ARMLCM_PATH_REQUEST_T_POS_ELLIPSE;
    p.ellipse_stretch = 0.5;
    p.ellipse_plane[0] = 2;
    p.ellipse_plane[1] = 0;
    assert_int_equal(armctl_msg_path_profiles(&p, &pos, &vel), ARMCTL_OK);
    assert_true(pos.kind == ARMCTL_PATH_POS_ELLIPSE && pos.plane[0] == 2 && pos.plane[1] == 0);
    assert_true(pos.horz_stretch == 0.5);

    p = good_path();
    p.pos_profile = ARMLCM_PATH_REQUEST_T_POS_FROM_POINTS;
    p.points_n = 3;
    p.points_t[1] = 0.5;
    p.points_t[2] = 1.0;
    p.points[1][0] = 0.2;
    p.points[2][0] = p.points[2][1] = p.points[2][2] = 1.0;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    assert_int_equal(armctl_msg_path_profiles(&p, &pos, &vel), ARMCTL_OK);
    assert_true(pos.kind == ARMCTL_PATH_POS_POINTS && pos.n_points == 3);
    assert_ptr_equal(pos.times, p.points_t);
    p.points_t[2] = 0.9;   /* increasing, in [0, 1], but does not reach t = 1 */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.points_t[2] = 1.0;
    p.points[2][1] = 0.8;   /* shape(1) != 1 */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.points[2][1] = 1.0;
    p.points[0][2] = 0.1;   /* shape(0) != 0 */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.pos_profile = 9;
    assert_int_equal(armctl_msg_path_profiles(&p, &pos, &vel), ARMCTL_EINVAL);
    /* the check runs on the tick thread: building the profiles allocates nothing */
    p = good_path();
    p.pos_profile = ARMLCM_PATH_REQUEST_T_POS_SIN_CURVE;
    p.sin_axes[1] = 1;
    p.sin_cycles[0] = p.sin_cycles[1] = p.sin_cycles[2] = 2;
    alloc_count_reset();
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    assert_int_equal(armctl_msg_path_profiles(&p, &pos, &vel), ARMCTL_OK);
    assert_int_equal(alloc_count(), 0);
}

/* The planner's bounds (path.h ARMCTL_PATH_MAX_*) hold at the message check,
 * so an accepted PATH always plans (issue 16: 1e308 limits overflowed). */
static void test_check_path_request_bounds(void **state)
{
    armlcm_path_request_t p = good_path();
    (void)state;
    p.target_position[1] = ARMCTL_PATH_MAX_POSITION;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.target_position[1] = -2 * ARMCTL_PATH_MAX_POSITION;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p = good_path();
    p.start_from_current = 0;
    p.start_position[2] = 1e308;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.start_from_current = 1;                     /* then start_position is unused */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p = good_path();
    p.max_velocity = ARMCTL_PATH_MAX_SPEED;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.max_velocity = 1e308;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
}

static void test_check_path_request(void **state)
{
    armlcm_path_request_t p = good_path();
    (void)state;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.max_velocity = 0;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p = good_path();
    p.start_velocity = 1.5;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p = good_path();
    p.target_velocity = -0.1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p = good_path();
    p.start_velocity = p.target_velocity = 1.0;  /* == max is allowed */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.max_velocity = NAN;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    /* max_angular_velocity: finite and >= 0 (0 = no limit), only with an orientation */
    p = good_path();
    p.orient_repr = ARMLCM_PATH_REQUEST_T_ORIENT_EULER;
    p.ctrlr_dof[5] = 1;
    p.euler_axes = 22;
    p.target_euler[2] = 1.5;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.max_angular_velocity = 0.5;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.max_angular_velocity = 1e3;   /* any positive limit, however loose */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.max_angular_velocity = -0.1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.max_angular_velocity = NAN;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    p.max_angular_velocity = INFINITY;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    p.orient_repr = ARMLCM_PATH_REQUEST_T_ORIENT_NONE;   /* unused without an orientation */
    p.ctrlr_dof[5] = 0;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.max_angular_velocity = -1.0;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p = good_path();
    p.start_position[0] = NAN;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    p.start_from_current = 1;  /* start is measured: the sent one is unused */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.start_from_current = 3;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    p = good_path();
    p.pos_profile = 9;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    p = good_path();
    p.n_sample_points = 1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.n_sample_points = ARMLCM_PATH_REQUEST_T_MAX_SAMPLE_POINTS + 1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p = good_path();
    p.pos_profile = ARMLCM_PATH_REQUEST_T_POS_ELLIPSE;
    p.ellipse_stretch = 0.5;
    p.ellipse_plane[0] = 2;
    p.ellipse_plane[1] = 0;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.ellipse_plane[1] = 2;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    p.ellipse_plane[1] = 3;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    p = good_path();
    p.pos_profile = ARMLCM_PATH_REQUEST_T_POS_SIN_CURVE;
    p.sin_axes[0] = 1;
    p.sin_cycles[0] = p.sin_cycles[1] = p.sin_cycles[2] = 1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.sin_cycles[2] = INFINITY;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    p = good_path();
    p.pos_profile = ARMLCM_PATH_REQUEST_T_POS_FROM_POINTS;
    p.points_n = 3;
    p.points_t[1] = 0.5;
    p.points_t[2] = 1.0;
    p.points[1][0] = 0.2;
    p.points[2][0] = p.points[2][1] = p.points[2][2] = 1.0;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.points_t[2] = 0.5;  /* not strictly increasing */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.points_t[2] = 1.5;  /* outside [0, 1] */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.points_t[2] = 1.0;
    p.points[2][1] = NAN;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    p.points[2][1] = 1.0;
    p.points_n = 17;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.points_n = 1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p = good_path();
    p.vel_profile = 2;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    p = good_path();
    p.gauss_n_sigma = 0;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.vel_profile = ARMLCM_PATH_REQUEST_T_VEL_LINEAR;  /* n_sigma unused */
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.acceleration = -1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p = good_path();
    p.dt = NAN;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    p.dt = 0;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    /* orientation: both quaternions checked unless the start is measured */
    p = good_path();
    p.orient_repr = ARMLCM_PATH_REQUEST_T_ORIENT_QUAT;
    p.ctrlr_dof[3] = p.ctrlr_dof[4] = p.ctrlr_dof[5] = 1;
    p.target_quat[0] = 1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    p.start_from_current = 1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.start_from_current = 0;
    p.start_quat[3] = -1;
    CHECK(armctl_msg_check_path_request(&p, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    p.ref_frame = 4;
    CHECK(armctl_msg_check_path_request(&p, 4, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
}

static armlcm_gains_t good_gains(void)
{
    armlcm_gains_t g;
    memset(&g, 0, sizeof g);
    g.kp = 100;
    g.ko = 100;
    g.kv = sqrt(200.0);
    g.n = 6;
    g.rest_mask[2] = 1;
    g.rest_q[2] = 1.57;
    g.joint_kp = 10;
    g.joint_kv = sqrt(10.0);
    g.sliding_kd = 160;
    g.sliding_lambda = 30;
    return g;
}

static void test_check_gains(void **state)
{
    armlcm_gains_t g = good_gains();
    (void)state;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    g.kp = -1;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    g = good_gains();
    g.ki = NAN;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    g = good_gains();
    g.use_vmax = 1;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);  /* vmax = 0 */
    g.vmax[0] = 0.5;
    g.vmax[1] = 1.0;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    g.ko = 0;  /* vmax divides by ko */
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    g.use_vmax = 0;  /* ko = 0 is fine without velocity limiting */
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    g.use_vmax = 5;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    g = good_gains();
    g.n = 0;
    CHECK(armctl_msg_check_gains(&g, 0, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    g = good_gains();
    g.rest_q[5] = INFINITY;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    g = good_gains();
    g.rest_mask[0] = -1;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    g = good_gains();
    g.sliding_lambda = -30;
    CHECK(armctl_msg_check_gains(&g, 6, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
}

static void test_check_control(void **state)
{
    armlcm_control_t c;
    (void)state;
    memset(&c, 0, sizeof c);
    CHECK(armctl_msg_check_control(&c, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);  /* op 0 */
    for (int op = ARMLCM_CONTROL_T_OP_STOP; op <= ARMLCM_CONTROL_T_OP_RESET_INTEGRATOR; op++) {
        c.op = (int8_t)op;
        c.controller = (op == ARMLCM_CONTROL_T_OP_SWITCH_CONTROLLER) ? ARMLCM_CONTROL_T_CONTROLLER_OSC : 99;
        CHECK(armctl_msg_check_control(&c, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    }
    c.op = 6;
    CHECK(armctl_msg_check_control(&c, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    c.op = ARMLCM_CONTROL_T_OP_SWITCH_CONTROLLER;
    c.controller = 4;
    CHECK(armctl_msg_check_control(&c, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    c.controller = -1;
    CHECK(armctl_msg_check_control(&c, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
}

static void test_check_status(void **state)
{
    armlcm_status_t s;
    (void)state;
    memset(&s, 0, sizeof s);
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    s.mode = ARMLCM_STATUS_T_MODE_STOPPED;
    s.fault = ARMLCM_STATUS_T_FAULT_OVERRUN;
    s.last_reject_reason = ARMLCM_STATUS_T_REASON_ORDER;
    s.last_reject_channel = ARMLCM_STATUS_T_CHANNEL_CONTROL;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    s.fault = 99;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    s.fault = 0;
    s.prev_mode = 4;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    s.prev_mode = 0;
    s.jitter_max_us = NAN;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    s.jitter_max_us = 0;
    s.last_reject_channel = ARMLCM_STATUS_T_CHANNEL_OBSTACLES;
    s.error_pos = 1e-3;
    s.error_orient = 0.01;
    s.error_joint = 0.2;
    s.x[0] = -0.4;
    s.ee_speed = 0.5;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    s.last_reject_channel = ARMLCM_STATUS_T_CHANNEL_OBSTACLES + 1;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    s.last_reject_channel = 0;
    s.x[2] = INFINITY;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    s.x[2] = 0;
    s.error_orient = NAN;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    s.error_orient = 0;
    s.ee_speed = -1e-9;
    CHECK(armctl_msg_check_status(&s, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
}

static armlcm_driver_status_t good_driver_status(void)
{
    armlcm_driver_status_t d;
    memset(&d, 0, sizeof d);
    d.clock = ARMLCM_DRIVER_STATUS_T_CLOCK_LOCKSTEP;
    d.n = 6;
    d.period_us = 1000;
    d.watchdog_us = 50000;
    d.mode = ARMLCM_DRIVER_STATUS_T_MODE_TORQUE;
    d.hand_mode = ARMLCM_DRIVER_STATUS_T_HAND_NONE;
    d.commands_applied = 12;
    return d;
}

static void test_check_driver_status(void **state)
{
    armlcm_driver_status_t d = good_driver_status();
    (void)state;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    d.mode = ARMLCM_DRIVER_STATUS_T_MODE_SAFE;   /* safe needs its cause */
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    d.safe_cause = ARMLCM_DRIVER_STATUS_T_CAUSE_WATCHDOG;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    d.safe_cause = ARMLCM_DRIVER_STATUS_T_CAUSE_SHUTDOWN + 1;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    d = good_driver_status();
    d.safe_cause = ARMLCM_DRIVER_STATUS_T_CAUSE_HOLD;   /* a cause without MODE_SAFE */
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    d = good_driver_status();
    d.clock = 2;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    d = good_driver_status();
    d.n_hand = 6;   /* hand joints, but hand_mode NONE */
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    d.hand_mode = ARMLCM_DRIVER_STATUS_T_HAND_HELD;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    d.hand_q[5] = NAN;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    d.hand_q[6] = NAN;   /* past n_hand */
    d.hand_q[5] = 0.5;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    d.n_hand = 9;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    d = good_driver_status();
    d.n = 0;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    d = good_driver_status();
    d.watchdog_trips = -1;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    d = good_driver_status();
    d.period_us = 0;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    d = good_driver_status();
    d.last_reject_reason = ARMLCM_STATUS_T_REASON_ORDER + 1;
    CHECK(armctl_msg_check_driver_status(&d, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
}

static armlcm_sim_command_t good_markers(void)
{
    armlcm_sim_command_t c;
    memset(&c, 0, sizeof c);
    c.op = ARMLCM_SIM_COMMAND_T_OP_MARKERS;
    c.n_markers = 2;
    c.marker_kind[1] = ARMLCM_SIM_COMMAND_T_MARKER_CAPSULE;
    c.marker_radius[0] = 0.02;
    c.marker_radius[1] = 0.005;
    c.marker_to[1][2] = 0.3;
    c.marker_rgba[0][0] = 1.0f;
    c.marker_rgba[0][3] = 0.5f;
    return c;
}

static void test_check_sim_command(void **state)
{
    armlcm_sim_command_t c = good_markers();
    (void)state;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.marker_radius[1] = 0;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    c = good_markers();
    c.marker_radius[2] = -1;   /* past n_markers: ignored */
    c.marker_pos[5][0] = NAN;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.marker_to[1][1] = INFINITY;   /* used by a capsule */
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    c = good_markers();
    c.marker_to[0][1] = INFINITY;   /* a sphere has no end: ignored */
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.marker_rgba[1][2] = 1.5f;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    c.marker_rgba[1][2] = NAN;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    c = good_markers();
    c.marker_kind[0] = 2;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    c = good_markers();
    c.n_markers = ARMLCM_SIM_COMMAND_T_MAX_MARKERS + 1;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    c.n_markers = 0;   /* clears the markers */
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.n_markers = -3;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);

    memset(&c, 0, sizeof c);
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);  /* op 0 */
    c.op = ARMLCM_SIM_COMMAND_T_OP_WRENCH;
    c.wrench_body = 7;
    c.wrench[2] = -20;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.wrench_body = 8;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    CHECK(armctl_msg_check_sim_command(&c, 0, reason), ARMCTL_OK, ARMCTL_MSG_OK);  /* nbody unknown */
    c.wrench_body = 0;   /* the world */
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    c.wrench_body = -1;  /* clear */
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.wrench[4] = NAN;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    c.op = ARMLCM_SIM_COMMAND_T_OP_RESET;   /* uses no field */
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    c.op = 4;
    CHECK(armctl_msg_check_sim_command(&c, 8, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
}

static void test_check_hand(void **state)
{
    const int limited[3] = { 1, 0, 1 };
    const double lo[3] = { -0.2, 0, -0.4 }, hi[3] = { 1.1, 0, 0.4 };
    armlcm_hand_t h;
    (void)state;
    memset(&h, 0, sizeof h);
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_OK, ARMCTL_MSG_OK);  /* HOLD_REF */
    h.mode = ARMLCM_HAND_T_MODE_OPEN;
    h.n = 99;   /* n unused outside MODE_POSITION */
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    h.mode = ARMLCM_HAND_T_MODE_CLOSE;
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    h.mode = ARMLCM_HAND_T_MODE_POSITION;
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    h.n = 3;
    h.q[0] = 1.0;
    h.q[1] = 5.0;   /* unlimited joint */
    h.q[2] = -0.3;
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    CHECK(armctl_msg_check_hand(&h, 2, limited, lo, hi, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    CHECK(armctl_msg_check_hand(&h, 0, NULL, NULL, NULL, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    h.q[2] = 0.45;
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    h.q[2] = NAN;
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    h.q[2] = 0;
    h.q[3] = NAN;   /* past n */
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    h.n = ARMLCM_HAND_T_NMAX + 1;
    CHECK(armctl_msg_check_hand(&h, 0, NULL, NULL, NULL, reason), ARMCTL_ESIZE, ARMCTL_MSG_JOINT_COUNT);
    h.mode = 4;
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
    h.mode = -1;
    CHECK(armctl_msg_check_hand(&h, 3, limited, lo, hi, reason), ARMCTL_EINVAL, ARMCTL_MSG_INVALID);
}

static void test_check_obstacles(void **state)
{
    armlcm_obstacles_t o;
    (void)state;
    memset(&o, 0, sizeof o);
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_OK, ARMCTL_MSG_OK);  /* n = 0 clears */
    o.n = 2;
    o.center[1][0] = 0.4;
    o.radius[0] = 0.05;
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);  /* radius[1] = 0 */
    o.radius[1] = 0.1;
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    o.radius[2] = NAN;   /* past n */
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_OK, ARMCTL_MSG_OK);
    o.center[1][2] = -INFINITY;
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    o.center[1][2] = 0;
    o.radius[0] = NAN;
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_ENONFINITE, ARMCTL_MSG_NONFINITE);
    o.radius[0] = -0.05;
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    o.radius[0] = 0.05;
    o.n = ARMLCM_OBSTACLES_T_MAX_OBSTACLES + 1;
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
    o.n = -1;
    CHECK(armctl_msg_check_obstacles(&o, reason), ARMCTL_ERANGE, ARMCTL_MSG_RANGE);
}

static void test_reason_names(void **state)
{
    (void)state;
    /* the reasons are status_t's REASON_* numbers, in order, and all named */
    assert_int_equal(ARMCTL_MSG_NREASONS, ARMLCM_STATUS_T_REASON_AUTH + 1);
    for (int r = 0; r < ARMCTL_MSG_NREASONS; r++)
        assert_string_not_equal(armctl_msg_reason_name(r), "unknown");
    assert_string_equal(armctl_msg_reason_name(ARMCTL_MSG_JOINT_COUNT), "joint_count");
    assert_string_equal(armctl_msg_reason_name(ARMCTL_MSG_NREASONS), "unknown");
    assert_string_equal(armctl_msg_reason_name(-1), "unknown");
    /* ids shared between types */
    assert_int_equal(ARMLCM_TARGET_T_ORIENT_QUAT, ARMLCM_PATH_REQUEST_T_ORIENT_QUAT);
    assert_int_equal(ARMLCM_TARGET_T_ORIENT_EULER, ARMLCM_PATH_REQUEST_T_ORIENT_EULER);
    assert_int_equal(ARMLCM_TARGET_T_ORIENT_NONE, ARMLCM_PATH_REQUEST_T_ORIENT_NONE);
    assert_int_equal(ARMLCM_STATE_T_NMAX, ARMCTL_NMAX);
    assert_int_equal(ARMLCM_COMMAND_T_NMAX, ARMCTL_NMAX);
    assert_int_equal(ARMLCM_TARGET_T_NMAX, ARMCTL_NMAX);
    assert_int_equal(ARMLCM_GAINS_T_NMAX, ARMCTL_NMAX);
    assert_int_equal(ARMLCM_COMMAND_T_MODE_HOLD, 0);  /* a zeroed command is the safe one */
    assert_int_equal(ARMLCM_ARM_INFO_T_NMAX, ARMCTL_NMAX);
    assert_int_equal(ARMLCM_HAND_T_MODE_HOLD_REF, 0);  /* a zeroed hand_t holds the hand */
    assert_int_equal(ARMLCM_DRIVER_STATUS_T_MODE_SAFE, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_type_table),
        cmocka_unit_test(test_alloc_count_counts),
        cmocka_unit_test(test_alloc_count_sees_generated_publish),
        cmocka_unit_test(test_decode_allocates_nothing),
        cmocka_unit_test(test_bad_buffers_rejected),
        cmocka_unit_test(test_memq_roundtrip_every_type),
        cmocka_unit_test(test_memq_typed_subscribe),
        cmocka_unit_test(test_check_state),
        cmocka_unit_test(test_check_command),
        cmocka_unit_test(test_check_target),
        cmocka_unit_test(test_check_path_request),
        cmocka_unit_test(test_check_path_request_bounds),
        cmocka_unit_test(test_check_path_request_profiles),
        cmocka_unit_test(test_check_gains),
        cmocka_unit_test(test_check_control),
        cmocka_unit_test(test_check_status),
        cmocka_unit_test(test_check_driver_status),
        cmocka_unit_test(test_check_sim_command),
        cmocka_unit_test(test_check_hand),
        cmocka_unit_test(test_check_obstacles),
        cmocka_unit_test(test_reason_names),
    };
    return cmocka_run_group_tests_name("lcm_types", tests, NULL, NULL);
}
