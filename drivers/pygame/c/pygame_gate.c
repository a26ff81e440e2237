/* pygame_gate: drivers/mujoco/armsim_cmd.c's COMMAND gate for the pygame
 * plant (Python, drivers/pygame/armctl_pygame/gate.py), so both drivers run
 * one implementation of the acceptance rules. armsim_cmd_gate holds an
 * armlcm_command_t, whose layout is lcm-gen's: Python never mirrors it, it
 * asks for the size and reads the few fields it needs through these calls.
 * With a key (pygame_gate_key) the gate authenticates COMMANDs as armsim's
 * does (msg_auth.h, inside armsim_cmd_offer) and the plant's STATEs are
 * signed here with the same key, sender id and counter (pygame_gate_sign).
 * Nothing here allocates or blocks. */
#include <string.h>
#include "armctl/status.h"
#include "armsim_cmd.h"

/* The gate and its key in one block (the gate first: armsim_cmd_* take a
 * pointer to the block as their armsim_cmd_gate). */
typedef struct pygame_gate {
    armsim_cmd_gate g;
    armctl_auth auth;                 /* off until pygame_gate_key */
    char channel[256];                /* the COMMAND channel, for the MAC */
} pygame_gate;

/* armsim_cmd_offer's verdicts, for Python to read (ctypes in_dll) rather than copy. */
extern const int pygame_gate_accepted, pygame_gate_duplicate, pygame_gate_rejected;
const int pygame_gate_accepted = ARMSIM_CMD_ACCEPTED;
const int pygame_gate_duplicate = ARMSIM_CMD_DUPLICATE;
const int pygame_gate_rejected = ARMSIM_CMD_REJECTED;

/* Bytes to allocate for one gate block (aligned for any C type). */
size_t pygame_gate_sizeof(void);
/* armsim_cmd_init(ndof, watchdog_us) on the block's gate, authentication off. */
void pygame_gate_init(pygame_gate *pg, int ndof, int64_t watchdog_us);
/* Authenticate every COMMAND offered from now on, as received on command_channel, with the
 * key file at path (after pygame_gate_init); ARMCTL_OK, or armctl_auth_load_key's status with
 * err naming the file and the fault (ARMCTL_EINVAL: a channel name longer than 255). */
int pygame_gate_key(pygame_gate *pg, const char *path, const char *command_channel, char *err, size_t errlen);
/* Sign buf[0..len), an encoded STATE about to go out on channel, with the gate's key
 * (armctl_auth_sign; a no-op without a key). */
int pygame_gate_sign(pygame_gate *pg, const char *channel, void *buf, size_t len);
/* The newest applied COMMAND: its mode (command_t.MODE_*), tau[0..15],
 * seq and the wall time it was accepted; returns 0 before the first (outputs untouched), 1 otherwise. */
int pygame_gate_newest(const pygame_gate *pg, int *mode, double tau[16], int64_t *seq, int64_t *wall_us);
/* The gate's part of driver_status_t at wall time now_us (armsim_cmd_status), as 15 int64:
 * command_seq, command_state_seq, command_age_us, commands_applied, commands_duplicate,
 * rejected_{size, fingerprint, joint_count, nonfinite, range, stale, invalid, order},
 * last_reject_reason, rejected_auth. */
void pygame_gate_status(const pygame_gate *pg, int64_t now_us, int64_t out[15]);

size_t pygame_gate_sizeof(void)
{
    return sizeof(pygame_gate);
}

void pygame_gate_init(pygame_gate *pg, int ndof, int64_t watchdog_us)
{
    armsim_cmd_init(&pg->g, ndof, watchdog_us);
    armctl_auth_off(&pg->auth);
    pg->channel[0] = 0;
}

int pygame_gate_key(pygame_gate *pg, const char *path, const char *command_channel, char *err, size_t errlen)
{
    armctl_auth_off(&pg->auth);
    if (strlen(command_channel) >= sizeof pg->channel) {
        if (errlen)
            err[0] = 0;
        return ARMCTL_EINVAL;
    }
    const int rc = armctl_auth_load_key(&pg->auth, path, err, errlen);
    if (rc != ARMCTL_OK)
        return rc;
    strcpy(pg->channel, command_channel);
    armsim_cmd_auth(&pg->g, &pg->auth, pg->channel);
    return ARMCTL_OK;
}

int pygame_gate_sign(pygame_gate *pg, const char *channel, void *buf, size_t len)
{
    return armctl_auth_sign(&pg->auth, channel, buf, len, armctl_auth_now_us());
}

int pygame_gate_newest(const pygame_gate *pg, int *mode, double tau[16], int64_t *seq, int64_t *wall_us)
{
    const armsim_cmd_gate *g = &pg->g;
    if (!g->have)
        return 0;
    *mode = g->newest.mode;
    memcpy(tau, g->newest.tau, sizeof g->newest.tau);
    *seq = g->newest.seq;
    *wall_us = g->newest_wall_us;
    return 1;
}

void pygame_gate_status(const pygame_gate *pg, int64_t now_us, int64_t out[15])
{
    const armsim_cmd_gate *g = &pg->g;
    armlcm_driver_status_t m;
    memset(&m, 0, sizeof m);
    armsim_cmd_status(g, now_us, &m);
    const int64_t v[15] = {m.command_seq, m.command_state_seq, m.command_age_us, m.commands_applied,
                           m.commands_duplicate, m.rejected_size, m.rejected_fingerprint,
                           m.rejected_joint_count, m.rejected_nonfinite, m.rejected_range,
                           m.rejected_stale, m.rejected_invalid, m.rejected_order,
                           m.last_reject_reason, m.rejected_auth};
    memcpy(out, v, sizeof v);
}
