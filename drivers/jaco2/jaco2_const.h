/* jaco2_const: every number jaco2d uses about the Kinova Jaco2 (addresses,
 * command codes, units, gains, limits, init parameters, timing), in one
 * place. Sources: shared/reference/abr_control.md §4.5 (the RS-485 layer
 * abr_jaco2 drives) and §8.4-8.5 (the arm), and the vendor header
 * Kinova.API.CommLayerUbuntu.h as issue 18 quotes it. A value that neither
 * gives is marked ASSUMED with the reason; those are the ones to confirm on
 * hardware first.
 *
 * Prefix J2_ (the generated arm header already owns JACO2_). */
#ifndef J2_CONST_H
#define J2_CONST_H

/* ---- vendor ABI ------------------------------------------------------------ */
#define J2_NO_ERROR_KINOVA 1        /* success return of every vendor function (not 0) */
#define J2_MSG_SIZE 20              /* bytes in an RS485_Message */
#define J2_MSGS_PER_USB_PACKET 3    /* at most 3 messages per USB packet */
#define J2_SOURCE_ADDRESS 0x00      /* the host (the API) */

/* Bus addresses: the six joint actuators base -> wrist, then the three fingers. */
#define J2_NJOINTS 6
/* A joint reading is plausible when its speed is under J2_PLAUSIBLE_SPEED_DEG_S
 * and its move since the last accepted reading matches the two readings'
 * mean speed times the time between them within J2_PLAUSIBLE_SLACK_DEG plus
 * half J2_PLAUSIBLE_ACC_DEG_S2 times that time squared (a corrupted float byte
 * breaks that by degrees to thousands of degrees). Anything else is a
 * corrupted reply: counted as invalid and never used, neither in STATE nor
 * as the pose a position hold keeps. */
#define J2_PLAUSIBLE_SPEED_DEG_S 1440.0
#define J2_PLAUSIBLE_SLACK_DEG 0.5
#define J2_PLAUSIBLE_ACC_DEG_S2 2.0e5
#define J2_NFINGERS 3
#define J2_ADDR_JOINT0 0x10         /* joint i is 0x10 + i, 0x10..0x15 */
#define J2_ADDR_FINGER0 0x16        /* finger k is 0x16 + k, 0x16..0x18 */

/* ---- RS-485 command codes ---------------------------------------------------- */
#define J2_GET_ACTUAL_POSITION 0x0001      /* -> 0x0002 */
#define J2_SEND_ACTUAL_POSITION 0x0002     /* reply: [0] current A, [1] position deg,
                                              [2] velocity deg/s, [3] torque (vendor header) */
#define J2_POSITION_COMMAND 0x0010         /* [0] = [1] = target deg -> 0x0011 */
#define J2_POSITION_AND_CURRENT 0x0011     /* reply, read like 0x0002 ([1] position, [3]
                                              torque per abr_jaco2; [2] as velocity ASSUMED) */
#define J2_SEND_ALL_VALUES_1 0x0015        /* reply to 0x0200: [1] deg, [2] deg/s, [3] -torque */
#define J2_PID_GAINS 0x0025                /* built by the reference, never sent (nor here) */
#define J2_REPORT_ERROR 0x0030             /* [1] error code (J2_ERR_*), [0] flags to clear */
#define J2_CLEAR_ERROR_FLAG 0x0033         /* [1] = the report's [0] */
#define J2_ACK 0x003F                      /* acknowledgement (of 0x0208; ASSUMED for 0x0212-5) */
#define J2_POSITION_AND_TORQUE 0x0200      /* the torque loop's packet -> 0x0015 */
#define J2_SWITCH_CONTROL_MODE 0x0203      /* [0] = 0 position, 1 torque -> 0x0204 */
#define J2_SWITCH_CONTROL_MODE_REPLY 0x0204/* [0] = 1 position, 257 torque, else refused */
#define J2_TORQUE_CONFIG_SAFETY 0x0208     /* [0] max torque N.m, [1] speed safety factor */
#define J2_TORQUE_CONFIG_FILTERS 0x0209    /* built by the reference, never sent (nor here) */
#define J2_TORQUE_CONTROL_LIMITS 0x0212    /* [0] control gain max, [1] torque-error rate limiter */
#define J2_TORQUE_CONFIG_FEEDFORWARD 0x0213/* feed-forward advanced */
#define J2_TORQUE_CONFIG_PARAMS_1 0x0214
#define J2_TORQUE_CONFIG_PARAMS_2 0x0215

#define J2_MODE_WORD_POSITION 0u           /* 0x0203 data */
#define J2_MODE_WORD_TORQUE 1u
#define J2_SWITCHED_POSITION 1u            /* 0x0204 replies */
#define J2_SWITCHED_TORQUE 257u

/* Error codes of 0x0030 [1] (abr_jaco2's table). */
#define J2_NERR_NAMES 10
#define J2_ERROR_NAMES { "none", "temperature", "temperature", "velocity", "position limitation", \
                         "absolute position", "relative position", "command", "current", "torque" }

/* ---- units ------------------------------------------------------------------ */
/* Wire: degrees and degrees per second; q = (deg pi / 180) mod 2 pi, dq = deg/s pi / 180
 * (not wrapped); torque N.m. Measured torque: state.tau = -[3] of each 0x0015 reply
 * (the reference's reading; checked against +g(q) at start with the real library). */
#define J2_PI 3.14159265358979323846
#define J2_DEG_PER_RAD (180.0 / J2_PI)

/* ---- the torque loop's 0x0200 packet ------------------------------------------ */
/* [3] = KP << 16 | CONTROL_MODE << 8 | DAMPING (U16 | U8 | U8) */
#define J2_TORQUE_CONTROL_MODE 1u
#define J2_TORQUE_KP { 1000u, 1500u, 1000u, 1750u, 1750u, 1750u }
#define J2_TORQUE_DAMPING { 0u, 0u, 0u, 0u, 0u, 0u }

/* ---- the eight-step torque-mode init (§4.5) ------------------------------------ */
/* step 2: feed-forward advanced: velocity-under gain, current->voltage, static friction, max */
#define J2_FF_VELOCITY_UNDER_GAIN 0.8f
#define J2_FF_CURRENT_VOLTAGE 125.0f
#define J2_FF_STATIC_FRICTION 2.0f
#define J2_FF_MAX_STATIC_FRICTION 2.0f
/* step 3: control parameters 1 */
#define J2_P1_VELOCITY_SAFETY_FILTER 50.0f
#define J2_P1_FEEDFORWARD_FILTER 1.0f
#define J2_P1_INACTIVITY_TIME 501.0f
#define J2_P1_ERROR_RESEND_TIME 200.0f
/* step 4: control parameters 2 */
#define J2_P2_SWITCH_THRESHOLD 5.0f
#define J2_P2_POSITION_LIMIT_DISTANCE 5.0f
#define J2_P2_ERROR_DEADBAND 1.0f
#define J2_P2_TORQUE_BRAKE 0.0f
/* step 5: control limits */
#define J2_LIM_CONTROL_GAIN_MAX 4.0f
#define J2_LIM_TORQUE_ERROR_RATE 0.02f      /* N.m */
/* step 6: torque safety; also jaco2d's own clamp of every torque it sends */
#define J2_MAX_TORQUE { 40.0, 80.0, 40.0, 20.0, 20.0, 20.0 }   /* N.m */
#define J2_SPEED_SAFETY_FACTOR 1.0f         /* 1.0 = off */

/* ---- timing ------------------------------------------------------------------ */
#define J2_BUS_LATENCY_US 1250      /* the reference's wait between write and read */
#define J2_REPLY_TIMEOUT_US 1700    /* replies later than this after the write are missing */
#define J2_PERIOD_US 2000           /* bus cycle (500 Hz: the reference's 2.7 ms loops, faster) */
#define J2_WATCHDOG_MS 50           /* no valid COMMAND -> position mode (arm's own: 200 ms) */
#define J2_ACTUATOR_TIMEOUT_MS 200  /* the actuators' fallback to position mode */
#define J2_STALL_ASSUME_FALLBACK_US 150000   /* torque packets this far apart (a stalled bus):
                                                assume the actuators fell back, re-init */
#define J2_MAX_READ 18              /* messages read per exchange (3 per joint) */
#define J2_INIT_TRIES 10            /* tries of each init step before it fails */
#define J2_CONNECT_TRIES 50         /* tries of the first position read */
#define J2_DEAD_BUS_CYCLES 50       /* cycles without a complete reply set -> bus fault */
#define J2_MAX_STALE_CYCLES 3       /* a joint's reply missing this many cycles running: no STATE
                                       (a value at most 6 ms old is published, never older) */

/* Plausibility of a reply (anything else is counted invalid, e.g. corrupted). */
#define J2_MAX_ABS_DEG 1.0e5
#define J2_MAX_ABS_DEG_S 5000.0
#define J2_MAX_ABS_TORQUE 500.0

/* ---- homing and the hand ---------------------------------------------------------- */
/* Home: the real arm's START_ANGLES (§8.4), rad. Bounded speed, deg/s. */
#define J2_HOME_Q { 0.0, 2.79, 2.62, 4.71, 0.0, 3.04 }
#define J2_HOME_SPEED_DEG_S 20.0
#define J2_HOME_TOLERANCE_DEG 0.5
/* Fingers: proximal joint angle, rad <-> wire units. ASSUMED: the simulated arm's
 * convention (degrees of the model's proximal joint); abr_jaco2 steps the real
 * fingers by +-100 units per call, so the real unit is not degrees. */
#define J2_FINGER_UNITS_PER_RAD J2_DEG_PER_RAD
#define J2_FINGER_OPEN_RAD (-0.2)   /* jaco2.xml proximal range [-0.2, 1.1], closed = ref 1.1 */
#define J2_FINGER_CLOSED_RAD 1.1
#define J2_HAND_EVERY 10            /* finger messages every 10th cycle (50 Hz) */

/* ---- the measured-torque sign check (real library only) ---------------------------- */
#define J2_SIGN_TOLERANCE 0.2       /* |tau - g| <= 20 % of |g| */
#define J2_SIGN_MIN_G 1.0           /* joints with |g| >= this N.m take part */
#define J2_SIGN_SETTLE_CYCLES 250   /* cycles held at a pose before measuring (0.5 s) */
#define J2_SIGN_AVG_CYCLES 50
/* Three poses near home with gravity on joints 1 and 2, rad. */
#define J2_SIGN_POSES { { 0.0, 2.79, 2.62, 4.71, 0.0, 3.04 }, \
                        { 0.0, 2.49, 2.92, 4.71, 0.0, 3.04 }, \
                        { 0.0, 3.04, 2.32, 4.71, 0.0, 3.04 } }

#endif
