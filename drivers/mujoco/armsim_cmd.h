/* armsim_cmd: which COMMANDs a driver applies (lcmtypes/README.md,
 * "Sequence numbers" and "Lockstep"), as a small state machine with
 * counters, separate from LCM and MuJoCo so any driver can reuse the rules.
 *
 * With a key (armsim_cmd_auth), a raw COMMAND buffer is first authenticated
 * (msg_auth.h: MAC over the channel and buffer, counter window and replay)
 * and dropped as REASON_AUTH if it fails; an unauthenticated COMMAND then
 * never refreshes the watchdog, so a driver that hears only those takes its
 * safe action. A raw COMMAND buffer is decoded and checked (msg_decode / msg_check with
 * the arm's ndof), then ordered against the newest applied one:
 *   seq above the newest applied                 -> accepted
 *   same seq and state_seq as the newest applied -> duplicate (ignored, counted)
 *   otherwise lower or equal seq                 -> order, unless no valid COMMAND
 *                                                   for >= watchdog: a new daemon
 *                                                   session, accepted
 * and, in lockstep, an accepted one must answer the awaited state
 * (state_seq == awaited) else it is stale. Rejections are counted per
 * status_t.REASON_*. No allocation, no I/O: safe on the tick. */
#ifndef ARMSIM_CMD_H
#define ARMSIM_CMD_H

#include <stddef.h>
#include <stdint.h>
#include "msg_auth.h"
#include "msg_check.h"

enum armsim_cmd_verdict {
    ARMSIM_CMD_ACCEPTED  = 0,
    ARMSIM_CMD_DUPLICATE = 1,
    ARMSIM_CMD_REJECTED  = 2
};

typedef struct armsim_cmd_gate {
    int ndof;
    int64_t watchdog_us;              /* wall time that ends a daemon session */
    int have;                         /* a COMMAND has been applied */
    armlcm_command_t newest;          /* the newest applied */
    int64_t newest_wall_us;           /* wall time it was accepted (duplicates do not refresh it) */
    int64_t applied, duplicates;
    int64_t rejected[ARMCTL_MSG_NREASONS];  /* per reason; [0] unused */
    int last_reason;
    armctl_auth *auth;                /* NULL: no authentication */
    const char *channel;              /* the COMMAND channel (the MAC covers it) */
} armsim_cmd_gate;

void armsim_cmd_init(armsim_cmd_gate *g, int ndof, int64_t watchdog_us);

/* Authenticate every COMMAND offered from now on with auth (caller-owned,
 * outlives the gate) as received on channel (caller-owned string). */
void armsim_cmd_auth(armsim_cmd_gate *g, armctl_auth *auth, const char *channel);

/* Offer one raw buffer received at wall time now_us. awaited_state_seq >= 0
 * (lockstep: the seq of the STATE being waited on) or -1 (realtime: any state).
 * On ARMSIM_CMD_ACCEPTED, g->newest is the command. */
int armsim_cmd_offer(armsim_cmd_gate *g, const void *buf, size_t len, int64_t now_us,
                     int64_t awaited_state_seq);

/* Write the gate's part of a driver_status_t at wall time now_us: command_seq,
 * command_state_seq, command_age_us (-1 before the first COMMAND), applied and
 * duplicate counts, rejections per reason and the last reason. */
void armsim_cmd_status(const armsim_cmd_gate *g, int64_t now_us, armlcm_driver_status_t *m);

#endif
