/* ksim_fw: a model of the Jaco2 actuators' firmware, as the simulated arm
 * runs it: six joint actuators (0x10-0x15) and three fingers (0x16-0x18).
 * Pure logic (no MuJoCo, no I/O): it answers RS-485 messages and turns the
 * mode of each joint into the torque applied on the next physics step.
 *
 * Behaviour (what jaco2d's tests lean on):
 *  - power-up in position mode, target = the measured position; a position
 *    command (0x0010) sets the target; the position loop is a stiff PD plus
 *    the bias torque (an ideal firmware: a held pose does not sag);
 *  - torque mode only after the init sequence: feed-forward (0x0213),
 *    parameters 1 and 2 (0x0214/5), limits (0x0212) and torque safety
 *    (0x0208) received since the last entry into position mode, then (after
 *    them) a 0x0200 validation packet in the last 100 ms whose torque matches the
 *    measured torque within the switch threshold (0x0215 word 0, N.m);
 *    otherwise the switch (0x0203, 1) is refused (reply 0);
 *  - in torque mode the 0x0200 torque is applied, clamped to the 0x0208
 *    limit; a command above it raises error 9 (torque), reported (0x0030)
 *    before every reply until cleared (0x0033);
 *  - no 0x0200 for 200 ms in torque mode -> position mode at the current
 *    pose (an event for the log);
 *  - every reply carries position (deg), velocity (deg/s) and the measured
 *    torque as the real arm's sensor reads it: word 3 = -torque (or +torque
 *    with the sign fault). */
#ifndef KSIM_FW_H
#define KSIM_FW_H

#include <stdint.h>
#include "kinova_abi.h"

#define KSIM_NJ 6
#define KSIM_NF 3
#define KSIM_TORQUE_TIMEOUT_US 200000
#define KSIM_VALIDATION_AGE_US 100000
#define KSIM_ERR_TORQUE 9u

enum { KSIM_MODE_POSITION = 0, KSIM_MODE_TORQUE = 1 };

enum ksim_cfg_bits {
    KSIM_CFG_FF = 1, KSIM_CFG_P1 = 2, KSIM_CFG_P2 = 4, KSIM_CFG_LIM = 8, KSIM_CFG_SAFETY = 16,
    KSIM_CFG_ALL = 31
};

typedef struct ksim_joint {
    int mode;
    double target_deg;
    unsigned cfg;
    double max_torque;        /* 0x0208 word 0 */
    double switch_threshold;  /* 0x0215 word 0 */
    double cmd_torque;        /* newest 0x0200 torque in torque mode */
    int64_t last_torque_us;   /* newest 0x0200 (-1 never) */
    double valid_torque;      /* newest 0x0200 torque, for the switch check */
    int64_t valid_us;
    uint32_t err_code, err_flags;   /* pending error (0: none) */
    double kp, kd;            /* position loop */
} ksim_joint;

/* what the firmware measures (filled by the arm process each step) */
typedef struct ksim_meas {
    double pos_deg[KSIM_NJ], vel_deg_s[KSIM_NJ], torque[KSIM_NJ];   /* torque: applied, N.m */
    double finger_deg[KSIM_NF];
} ksim_meas;

/* an event for the log */
typedef struct ksim_event {
    int64_t t_us;
    int joint;
    int kind;                 /* KSIM_EV_* */
    double a, b;
    int64_t last_torque_us;
} ksim_event;
enum { KSIM_EV_TORQUE_MODE = 1, KSIM_EV_POSITION_MODE = 2, KSIM_EV_TIMEOUT = 3, KSIM_EV_REFUSED = 4,
       KSIM_EV_OVER_LIMIT = 5, KSIM_EV_ERROR_RAISED = 6, KSIM_EV_ERROR_CLEARED = 7 };
#define KSIM_MAX_EVENTS 64

typedef struct ksim_fw {
    ksim_joint j[KSIM_NJ];
    double finger_target_deg[KSIM_NF];
    int sign_flip;            /* fault: the sensor reports +torque */
    ksim_event ev[KSIM_MAX_EVENTS];
    int nev;                  /* events since the caller last took them */
    int64_t torque_packets, refused, over_limit, unknown;
} ksim_fw;

void ksim_fw_init(ksim_fw *f, const ksim_meas *m);

/* One message at now_us; writes up to 3 replies, returns how many. */
int ksim_fw_handle(ksim_fw *f, const RS485_Message *in, const ksim_meas *m, int64_t now_us,
                   RS485_Message out[3]);

/* The torque each joint applies this step (N.m): torque mode -> the command;
 * position mode -> bias + kp (target - q) - kd dq; clamped to the safety
 * limit (or max_torque_hw before 0x0208). Runs the 200 ms timeout. */
void ksim_fw_torques(ksim_fw *f, const ksim_meas *m, const double bias[KSIM_NJ],
                     const double max_torque_hw[KSIM_NJ], int64_t now_us, double tau[KSIM_NJ]);

/* Raise an actuator error (fault injection). */
void ksim_fw_raise(ksim_fw *f, int joint, uint32_t code, int64_t now_us);

#endif
