/* msg_decode: checked decoding of armlcm messages (see msg_decode.h).
 * One macro stamps out the same three checks for every type, so no
 * function-pointer casts are needed (the code stays -pedantic clean) and each
 * wrapper calls lcm-gen's typed decoder directly. */
#include <limits.h>
#include <stdint.h>
#include "msg_decode.h"

/* The first 8 bytes of an LCM message: its type fingerprint, big-endian. */
static int64_t fingerprint_of(const void *buf)
{
    const uint8_t *b = buf;
    uint64_t v = 0;
    for (int i = 0; i < 8; i++)
        v = (v << 8) | b[i];
    return (int64_t)v;
}

static int fail(int *reason, int why)
{
    if (reason)
        *reason = why;
    return ARMCTL_EDECODE;
}

/* Checks shared by every type, given the type's hash and its decoder's result. */
#define ARMCTL_MSG_DECODE_BODY(TYPE)                                            \
    if (reason)                                                                 \
        *reason = ARMCTL_MSG_OK;                                                \
    if (len < 8 || len > (size_t)INT_MAX)                                       \
        return fail(reason, ARMCTL_MSG_SIZE);                                   \
    if (fingerprint_of(buf) != __armlcm_##TYPE##_get_hash())                    \
        return fail(reason, ARMCTL_MSG_FINGERPRINT);                            \
    {                                                                           \
        int used = armlcm_##TYPE##_decode(buf, 0, (int)len, out);               \
        if (used < 0 || (size_t)used != len)                                    \
            return fail(reason, ARMCTL_MSG_SIZE);                               \
    }                                                                           \
    return ARMCTL_OK;

int armctl_msg_decode_state(const void *buf, size_t len, armlcm_state_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(state_t)
}

int armctl_msg_decode_command(const void *buf, size_t len, armlcm_command_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(command_t)
}

int armctl_msg_decode_target(const void *buf, size_t len, armlcm_target_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(target_t)
}

int armctl_msg_decode_path_request(const void *buf, size_t len, armlcm_path_request_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(path_request_t)
}

int armctl_msg_decode_gains(const void *buf, size_t len, armlcm_gains_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(gains_t)
}

int armctl_msg_decode_control(const void *buf, size_t len, armlcm_control_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(control_t)
}

int armctl_msg_decode_status(const void *buf, size_t len, armlcm_status_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(status_t)
}

int armctl_msg_decode_driver_status(const void *buf, size_t len, armlcm_driver_status_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(driver_status_t)
}

int armctl_msg_decode_sim_command(const void *buf, size_t len, armlcm_sim_command_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(sim_command_t)
}

int armctl_msg_decode_hand(const void *buf, size_t len, armlcm_hand_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(hand_t)
}

int armctl_msg_decode_obstacles(const void *buf, size_t len, armlcm_obstacles_t *out, int *reason)
{
    ARMCTL_MSG_DECODE_BODY(obstacles_t)
}
