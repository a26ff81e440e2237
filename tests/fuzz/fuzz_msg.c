/* libFuzzer target: one LCM message type through the daemon's entry point,
 * checked decode (core/daemon/msg_decode.h) then validation (msg_check.h).
 * Built once per type with -DFUZZ_TYPE=<type> (tests/fuzz/module.mk).
 *
 * Properties, beyond "no crash, no ASan/UBSan report":
 *   - a buffer that decodes is exactly one encoding: its encoded size is the
 *     length and re-encoding the decoded struct gives the same bytes;
 *   - a failed decode or check always names a reason, a passed one never;
 *   - the check is deterministic and depends only on the message (run twice);
 *   - an accepted message with a joint count is accepted again with that
 *     count as the arm's ndof, and its joint values are finite;
 *   - authenticated types (msg_auth.h; all but driver_status): the raw input
 *     never authenticates under a key (it carries no valid MAC), a failed
 *     verify always names REASON_AUTH, and a decoded input signed with the
 *     key verifies exactly once (then it is a replay). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "msg_decode.h"
#include "msg_auth.h"
#include "msg_check.h"

#define CAT_(a, b) a##b
#define CAT(a, b) CAT_(a, b)
#define CAT3(a, b, c) CAT(CAT(a, b), c)

#define MSG_T        CAT3(armlcm_, FUZZ_TYPE, _t)
#define MSG_DECODE   CAT(armctl_msg_decode_, FUZZ_TYPE)
#define MSG_ENCODE   CAT3(armlcm_, FUZZ_TYPE, _t_encode)
#define MSG_ENC_SIZE CAT3(armlcm_, FUZZ_TYPE, _t_encoded_size)

#define FUZZ_STATE 1
#define FUZZ_COMMAND 2
#define FUZZ_TARGET 3
#define FUZZ_PATH_REQUEST 4
#define FUZZ_GAINS 5
#define FUZZ_CONTROL 6
#define FUZZ_STATUS 7
#define FUZZ_DRIVER_STATUS 8
#define FUZZ_SIM_COMMAND 9
#define FUZZ_HAND 10
#define FUZZ_OBSTACLES 11

#define die(...) do { fprintf(stderr, "fuzz_msg: " __VA_ARGS__); fputc('\n', stderr); abort(); } while (0)

/* The check with the arm-specific arguments a daemon would pass (0 = any). */
static int check(const MSG_T *m, int ndof, int nframes, int *reason)
{
    (void)ndof;
    (void)nframes;
#if FUZZ_ID == FUZZ_STATE
    return armctl_msg_check_state(m, ndof, reason);
#elif FUZZ_ID == FUZZ_COMMAND
    return armctl_msg_check_command(m, ndof, reason);
#elif FUZZ_ID == FUZZ_TARGET
    return armctl_msg_check_target(m, ndof, nframes, reason);
#elif FUZZ_ID == FUZZ_PATH_REQUEST
    return armctl_msg_check_path_request(m, nframes, reason);
#elif FUZZ_ID == FUZZ_GAINS
    return armctl_msg_check_gains(m, ndof, reason);
#elif FUZZ_ID == FUZZ_CONTROL
    return armctl_msg_check_control(m, reason);
#elif FUZZ_ID == FUZZ_STATUS
    return armctl_msg_check_status(m, reason);
#elif FUZZ_ID == FUZZ_DRIVER_STATUS
    return armctl_msg_check_driver_status(m, reason);
#elif FUZZ_ID == FUZZ_SIM_COMMAND
    return armctl_msg_check_sim_command(m, nframes, reason);   /* nframes stands for the body count */
#elif FUZZ_ID == FUZZ_HAND
    return armctl_msg_check_hand(m, ndof, NULL, NULL, NULL, reason);
#elif FUZZ_ID == FUZZ_OBSTACLES
    return armctl_msg_check_obstacles(m, reason);
#else
#error "FUZZ_ID: unknown type"
#endif
}

/* Joint count of a message that has one, else 0. */
static int joint_count(const MSG_T *m)
{
    (void)m;
#if FUZZ_ID == FUZZ_STATE || FUZZ_ID == FUZZ_COMMAND || FUZZ_ID == FUZZ_GAINS
    return m->n;
#elif FUZZ_ID == FUZZ_TARGET
    return m->kind == ARMLCM_TARGET_T_KIND_JOINT ? m->n : 0;
#else
    return 0;
#endif
}

static void check_accepted(const MSG_T *m)
{
    (void)m;
#if FUZZ_ID == FUZZ_STATE
    for (int i = 0; i < m->n; i++)
        if (!isfinite(m->q[i]) || !isfinite(m->dq[i]))
            die("accepted state with non-finite q/dq[%d]", i);
#elif FUZZ_ID == FUZZ_COMMAND
    if (m->mode == ARMLCM_COMMAND_T_MODE_TORQUE)
        for (int i = 0; i < m->n; i++)
            if (!isfinite(m->tau[i]))
                die("accepted TORQUE command with non-finite tau[%d]", i);
#endif
}

/* A keyed receiver's first step on the raw input, then a signed copy. */
static void check_auth(const uint8_t *data, size_t size, unsigned char *copy, int decoded)
{
#if FUZZ_ID != FUZZ_DRIVER_STATUS
    static armctl_auth tx, rx;       /* static: the fuzzer's one sender and receiver */
    static int ready;
    int reason = -1;
    if (!ready) {
        static const unsigned char key[ARMCTL_AUTH_KEYBYTES] = { 1, 2, 3 };
        if (armctl_auth_init(&tx, key, 0) || armctl_auth_init(&rx, key, 0))
            die("libsodium did not initialise");
        ready = 1;
    }
    if (armctl_auth_verify(&rx, "FUZZ_CH", data, size, armctl_auth_now_us(), &reason) == ARMCTL_OK)
        die("a fuzzed buffer of %zu bytes authenticated", size);
    if (reason != ARMCTL_MSG_AUTH)
        die("verify failed with reason %d", reason);
    if (!decoded)
        return;
    memcpy(copy, data, size);
    if (armctl_auth_sign(&tx, "FUZZ_CH", copy, size, armctl_auth_now_us()) != ARMCTL_OK)
        die("a decoded message of %zu bytes could not be signed", size);
    if (armctl_auth_verify(&rx, "FUZZ_CH", copy, size, armctl_auth_now_us(), &reason) != ARMCTL_OK)
        die("a signed message did not verify");
    if (armctl_auth_verify(&rx, "FUZZ_CH", copy, size, armctl_auth_now_us(), &reason) == ARMCTL_OK)
        die("a replayed message verified");
#else
    (void)data; (void)size; (void)copy; (void)decoded;   /* DRIVER carries no MAC */
#endif
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static MSG_T m;                  /* static: some types are several kB */
    static unsigned char again[65536];
    int reason = -1;
    memset(&m, 0, sizeof m);
    int rc = MSG_DECODE(data, size, &m, &reason);
    check_auth(data, size, again, rc == ARMCTL_OK && size <= sizeof again);
    if (rc != ARMCTL_OK) {
        if (rc != ARMCTL_EDECODE || (reason != ARMCTL_MSG_SIZE && reason != ARMCTL_MSG_FINGERPRINT))
            die("decode failed with status %d, reason %d", rc, reason);
        return 0;
    }
    if (reason != ARMCTL_MSG_OK)
        die("decode passed with reason %d", reason);
    int n = MSG_ENC_SIZE(&m);
    if (n < 0 || (size_t)n != size || (size_t)n > sizeof again)
        die("decoded %zu bytes but the encoding is %d", size, n);
    if (MSG_ENCODE(again, 0, n, &m) != n || memcmp(again, data, size) != 0)
        die("re-encoding the decoded message differs from the input");

    int r1 = -1, r2 = -1;
    int c1 = check(&m, 0, 0, &r1), c2 = check(&m, 0, 0, &r2);
    if (c1 != c2 || r1 != r2)
        die("check not deterministic: %d/%d vs %d/%d", c1, r1, c2, r2);
    if ((c1 == ARMCTL_OK) != (r1 == ARMCTL_MSG_OK) || r1 < 0 || r1 >= ARMCTL_MSG_NREASONS)
        die("check status %d with reason %d", c1, r1);
    if (c1 != ARMCTL_OK)
        return 0;
    check_accepted(&m);
    int nj = joint_count(&m);
    if (nj > 0 && check(&m, nj, 0, &r1) != ARMCTL_OK)
        die("accepted with ndof 0 but not with its own n = %d (reason %d)", nj, r1);
    if (nj > 0 && nj < ARMCTL_NMAX && check(&m, nj + 1, 0, &r1) != ARMCTL_ESIZE)
        die("accepted n = %d as an arm of %d joints", nj, nj + 1);
    return 0;
}
