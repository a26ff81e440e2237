/* jaco2_proto: the RS-485 packet layer of jaco2d. Builds every message the
 * driver sends and sorts the replies of one exchange, with no I/O, so it is
 * tested byte for byte (tests/jaco2/test_jaco2_proto.c).
 *
 * A message is the vendor's 20-byte RS485_Message: short Command; unsigned
 * char SourceAddress, DestinationAddress; 16 payload bytes read as bytes, 4
 * IEEE binary32 floats or 4 unsigned 32-bit ints, all little-endian. The
 * struct below has exactly that layout on the little-endian targets the
 * vendor ships for (static-asserted); payload words are read and written
 * through j2_set_f / j2_get_u etc., which go through explicit little-endian
 * bytes, so the packet bytes are the same on any host. */
#ifndef J2_PROTO_H
#define J2_PROTO_H

#include <stddef.h>
#include <stdint.h>
#include "jaco2_const.h"

typedef struct j2_msg {
    int16_t command;
    uint8_t source;
    uint8_t dest;
    uint8_t data[16];     /* 4 little-endian words */
} j2_msg;

/* C99 static assert: the ABI is 20 bytes, command at 0, addresses at 2 and 3. */
typedef char j2_msg_size_is_20[(sizeof(j2_msg) == J2_MSG_SIZE) ? 1 : -1];
typedef char j2_msg_data_at_4[(offsetof(j2_msg, data) == 4) ? 1 : -1];

/* word k (0..3) of the payload */
void j2_set_u(j2_msg *m, int k, uint32_t v);
void j2_set_f(j2_msg *m, int k, float v);
uint32_t j2_get_u(const j2_msg *m, int k);
float j2_get_f(const j2_msg *m, int k);
/* Command as an unsigned 16-bit code (the field is a signed short on the wire). */
unsigned j2_command(const j2_msg *m);

/* ---- messages to the six joints (out: 6 messages, joint i to 0x10 + i) ---- */
void j2_build_get_position(j2_msg out[J2_NJOINTS]);
/* mode: J2_MODE_WORD_POSITION or J2_MODE_WORD_TORQUE */
void j2_build_switch_mode(j2_msg out[J2_NJOINTS], uint32_t mode);
void j2_build_feedforward(j2_msg out[J2_NJOINTS]);
void j2_build_params1(j2_msg out[J2_NJOINTS]);
void j2_build_params2(j2_msg out[J2_NJOINTS]);
void j2_build_control_limits(j2_msg out[J2_NJOINTS]);
void j2_build_torque_safety(j2_msg out[J2_NJOINTS]);
/* 0x0200: position deg (6), torque N.m (6, already clamped by the caller),
 * gain/mode word per joint. Used by the torque loop and by init step 7. */
void j2_build_position_torque(j2_msg out[J2_NJOINTS], const float pos_deg[J2_NJOINTS],
                              const float tau[J2_NJOINTS]);
/* 0x0010: target deg in words 0 and 1 */
void j2_build_position(j2_msg out[J2_NJOINTS], const float target_deg[J2_NJOINTS]);
/* ---- single messages ---- */
void j2_build_finger_position(j2_msg *out, int finger, float target);
void j2_build_finger_get_position(j2_msg *out, int finger);
/* 0x0033 to addr, clearing the flags a 0x0030 report carried in its word 0 */
void j2_build_clear_error(j2_msg *out, uint8_t addr, uint32_t flags);

/* Clamp tau (N.m) to the torque-safety limits J2_MAX_TORQUE, NaN -> 0. */
void j2_clamp_torque(const double tau[J2_NJOINTS], float out[J2_NJOINTS], int *nclamped);

/* ---- replies of one exchange ---- */
typedef struct j2_joint_reply {
    int got;              /* a valid reply of the awaited code arrived */
    int feedback;         /* it is a feedback reply (0x0002, 0x0011, 0x0015): the next three are set */
    float pos_deg, vel_deg_s, torque_wire;   /* words 1, 2, 3 of it */
    uint32_t word0;       /* word 0 (switch replies: the mode; acks: the code) */
} j2_joint_reply;

#define J2_MAX_ERR_REPORTS 8
typedef struct j2_error_report {
    uint8_t addr;
    uint32_t flags, code;
} j2_error_report;

typedef struct j2_replies {
    j2_joint_reply joint[J2_NJOINTS];
    j2_joint_reply finger[J2_NFINGERS];
    int missing;          /* joints (of the ones asked) without the awaited reply */
    int duplicate;        /* a second awaited reply from the same address (the first is kept) */
    int unknown_addr;     /* from an address that is not a joint or a finger */
    int invalid;          /* non-finite or implausible values (e.g. corrupted) */
    int other;            /* known address, another code (acks, all-values 2/3, ...) */
    int nerrors;          /* 0x0030 reports, first J2_MAX_ERR_REPORTS kept */
    j2_error_report errors[J2_MAX_ERR_REPORTS];
} j2_replies;

/* Sort n received messages. awaited: the reply code expected from each joint
 * (e.g. 0x0015); finger_awaited: from each finger, 0 if none asked.
 * ask_mask: bit i (0..5) joint i asked, bit 6 + k finger k asked; an asked
 * address without its awaited reply is counted missing. */
#define J2_ASK_JOINTS 0x3fu
#define J2_ASK_FINGERS 0x1c0u
void j2_sort_replies(const j2_msg *in, int n, unsigned awaited, unsigned finger_awaited,
                     unsigned ask_mask, j2_replies *out);

/* q (rad, wrapped into [0, 2 pi)), dq (rad/s) and state-sign torque from a reply. */
double j2_q_from_deg(double deg);
double j2_dq_from_deg_s(double deg_s);
double j2_tau_from_wire(double torque_wire);

#endif
