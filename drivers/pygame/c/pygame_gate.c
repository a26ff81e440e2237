/* pygame_gate: drivers/mujoco/armsim_cmd.c's COMMAND gate for the pygame
 * plant (Python, drivers/pygame/armctl_pygame/gate.py), so both drivers run
 * one implementation of the acceptance rules. armsim_cmd_gate holds an
 * armlcm_command_t, whose layout is lcm-gen's: Python never mirrors it, it
 * asks for the size and reads the few fields it needs through these calls.
 * Nothing here allocates or blocks. */
#include <string.h>
#include "armsim_cmd.h"

/* armsim_cmd_offer's verdicts, for Python to read (ctypes in_dll) rather than copy. */
extern const int pygame_gate_accepted, pygame_gate_duplicate, pygame_gate_rejected;
const int pygame_gate_accepted = ARMSIM_CMD_ACCEPTED;
const int pygame_gate_duplicate = ARMSIM_CMD_DUPLICATE;
const int pygame_gate_rejected = ARMSIM_CMD_REJECTED;

/* Bytes to allocate for one armsim_cmd_gate (aligned for any C type). */
size_t pygame_gate_sizeof(void);
/* The newest applied COMMAND: its mode (command_t.MODE_*), tau[0..15],
 * seq and the wall time it was accepted; returns 0 before the first (outputs untouched), 1 otherwise. */
int pygame_gate_newest(const armsim_cmd_gate *g, int *mode, double tau[16], int64_t *seq, int64_t *wall_us);
/* The gate's part of driver_status_t at wall time now_us (armsim_cmd_status), as 15 int64:
 * command_seq, command_state_seq, command_age_us, commands_applied, commands_duplicate,
 * rejected_{size, fingerprint, joint_count, nonfinite, range, stale, invalid, order},
 * last_reject_reason, 0 (spare). */
void pygame_gate_status(const armsim_cmd_gate *g, int64_t now_us, int64_t out[15]);

size_t pygame_gate_sizeof(void)
{
    return sizeof(armsim_cmd_gate);
}

int pygame_gate_newest(const armsim_cmd_gate *g, int *mode, double tau[16], int64_t *seq, int64_t *wall_us)
{
    if (!g->have)
        return 0;
    *mode = g->newest.mode;
    memcpy(tau, g->newest.tau, sizeof g->newest.tau);
    *seq = g->newest.seq;
    *wall_us = g->newest_wall_us;
    return 1;
}

void pygame_gate_status(const armsim_cmd_gate *g, int64_t now_us, int64_t out[15])
{
    armlcm_driver_status_t m;
    memset(&m, 0, sizeof m);
    armsim_cmd_status(g, now_us, &m);
    const int64_t v[15] = {m.command_seq, m.command_state_seq, m.command_age_us, m.commands_applied,
                           m.commands_duplicate, m.rejected_size, m.rejected_fingerprint,
                           m.rejected_joint_count, m.rejected_nonfinite, m.rejected_range,
                           m.rejected_stale, m.rejected_invalid, m.rejected_order,
                           m.last_reject_reason, 0};
    memcpy(out, v, sizeof v);
}
