/* msg_decode: checked decoding of armlcm messages from raw LCM buffers.
 *
 * lcm-gen's armlcm_<type>_decode() returns < 0 for both a truncated buffer
 * and a wrong fingerprint, and accepts trailing bytes. STATUS counts those
 * reasons separately and every armlcm type has one exact encoded size, so
 * these wrappers check, in order: at least the 8-byte fingerprint present
 * (else SIZE), fingerprint equal to the type's (else FINGERPRINT), the body
 * decodes and uses exactly `len` bytes (else SIZE). They return ARMCTL_OK or
 * ARMCTL_EDECODE, storing the armctl_msg_reason in *reason if not NULL.
 * Values are not validated here: call armctl_msg_check_<type>() next.
 * On failure *out may be partly written (lcm-gen decodes field by field), so
 * decode into scratch and copy over the live message only once both the
 * decode and the check pass. Decoding writes only *out, allocates nothing (all arrays are fixed-size;
 * proven in tests/unit/test_lcm_types.c) and keeps no state of its own
 * (lcm-gen caches each type's hash in a static on first use). */
#ifndef ARMCTL_MSG_DECODE_H
#define ARMCTL_MSG_DECODE_H

#include <stddef.h>
#include "msg_check.h"

/* Decode buf[0..len) as one <type>: ARMCTL_OK, or ARMCTL_EDECODE with *reason
 * ARMCTL_MSG_SIZE / ARMCTL_MSG_FINGERPRINT (reason may be NULL). */
int armctl_msg_decode_state(const void *buf, size_t len, armlcm_state_t *out, int *reason);
int armctl_msg_decode_command(const void *buf, size_t len, armlcm_command_t *out, int *reason);
int armctl_msg_decode_target(const void *buf, size_t len, armlcm_target_t *out, int *reason);
int armctl_msg_decode_path_request(const void *buf, size_t len, armlcm_path_request_t *out, int *reason);
int armctl_msg_decode_gains(const void *buf, size_t len, armlcm_gains_t *out, int *reason);
int armctl_msg_decode_control(const void *buf, size_t len, armlcm_control_t *out, int *reason);
int armctl_msg_decode_status(const void *buf, size_t len, armlcm_status_t *out, int *reason);
int armctl_msg_decode_driver_status(const void *buf, size_t len, armlcm_driver_status_t *out, int *reason);
int armctl_msg_decode_sim_command(const void *buf, size_t len, armlcm_sim_command_t *out, int *reason);
int armctl_msg_decode_hand(const void *buf, size_t len, armlcm_hand_t *out, int *reason);
int armctl_msg_decode_obstacles(const void *buf, size_t len, armlcm_obstacles_t *out, int *reason);
/* arm_info_t has strings (only clients decode it, in Python): no checked C
 * decoder, since lcm-gen's C decoder allocates every string. */

#endif
