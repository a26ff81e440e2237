/* jaco2_arm: the Jaco2 as jaco2d drives it over the bus: connect, the
 * position-mode switch, the eight-step torque-mode init of the reference
 * (abr_control.md §4.5), and one control cycle in either mode. It keeps the
 * newest measurement of each joint and finger, answers actuator error
 * reports (0x0030) by queueing a clear (0x0033) into the next cycle's
 * write, and keeps the last reports in a small ring for the exit summary
 * (nothing is printed from a cycle).
 *
 * Init steps retry a bounded number of times (J2_INIT_TRIES) and fail with
 * an error naming the step and every joint that did not answer. */
#ifndef J2_ARM_H
#define J2_ARM_H

#include <signal.h>
#include "jaco2_bus.h"

#define J2_ERR_RING 16

typedef struct j2_arm {
    j2_bus *bus;
    const volatile sig_atomic_t *stop;   /* checked between init tries (may be NULL) */
    /* newest measurement, wire units */
    float pos_deg[J2_NJOINTS], vel_deg_s[J2_NJOINTS], torque_wire[J2_NJOINTS];
    float finger_deg[J2_NFINGERS];
    int have_fingers;
    int have_pos[J2_NJOINTS];   /* a plausible reading has been taken */
    int64_t pos_us[J2_NJOINTS]; /* when (CLOCK_MONOTONIC) */
    int64_t sample_us;          /* CLOCK_MONOTONIC of the newest cycle's read */
    int miss_run[J2_NJOINTS];   /* consecutive cycles each joint did not answer */
    int stale_run;              /* the largest of them: the age, in cycles, of the oldest value */
    int torque_mode;            /* the joints acknowledged torque mode (257) */
    /* error reports to clear in the next cycle */
    int nclear;
    j2_msg clear[J2_NJOINTS + J2_NFINGERS];
    /* counters */
    int64_t torque_inits, torque_init_failures, position_switches, cycles, cycles_incomplete;
    int64_t torques_clamped, clears_sent;
    /* ring of the newest error reports */
    int64_t nerr;
    j2_error_report err[J2_ERR_RING];
    int64_t err_us[J2_ERR_RING];
} j2_arm;

void j2_arm_init(j2_arm *a, j2_bus *bus, const volatile sig_atomic_t *stop);

/* Bus connect, then read positions (0x0001 -> 0x0002) until all six answer. */
int j2_arm_connect(j2_arm *a, char *err, size_t errlen);
/* 0x0203 with 0 until all six reply 1 ("switched to position"). */
int j2_arm_position_mode(j2_arm *a, char *err, size_t errlen);
/* The eight steps; on success a->torque_mode = 1. On failure the arm is left
 * where the firmware is (position mode unless every joint switched). */
int j2_arm_torque_init(j2_arm *a, char *err, size_t errlen);

/* One cycle: tau (N.m, state sign, clamped here) in torque mode with 0x0200,
 * or target_deg with 0x0010 in position mode; finger_msgs go in the same
 * write. Returns 1 if all six joints answered (a->pos_deg etc. are this
 * cycle's), 0 if not (a joint that did not answer keeps its previous
 * values; a->stale_run says how old the oldest is), J2_EIO. */
int j2_arm_cycle_torque(j2_arm *a, const double tau[J2_NJOINTS], const j2_msg *finger_msgs, int nfinger);
int j2_arm_cycle_position(j2_arm *a, const float target_deg[J2_NJOINTS], const j2_msg *finger_msgs,
                          int nfinger);

#endif
