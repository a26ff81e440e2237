/* armsim_cmd: COMMAND acceptance rules (see armsim_cmd.h). */
#include <string.h>
#include "armsim_cmd.h"
#include "msg_decode.h"

void armsim_cmd_init(armsim_cmd_gate *g, int ndof, int64_t watchdog_us)
{
    memset(g, 0, sizeof *g);
    g->ndof = ndof;
    g->watchdog_us = watchdog_us;
    g->newest.seq = -1;
    g->newest.state_seq = -1;
}

void armsim_cmd_auth(armsim_cmd_gate *g, armctl_auth *auth, const char *channel)
{
    g->auth = auth;
    g->channel = channel;
}

static int reject(armsim_cmd_gate *g, int reason)
{
    g->rejected[reason]++;
    g->last_reason = reason;
    return ARMSIM_CMD_REJECTED;
}

int armsim_cmd_offer(armsim_cmd_gate *g, const void *buf, size_t len, int64_t now_us,
                     int64_t awaited_state_seq)
{
    armlcm_command_t c;
    int reason = 0;
    if (g->auth && armctl_auth_verify(g->auth, g->channel, buf, len, armctl_auth_now_us(), &reason))
        return reject(g, reason);
    if (armctl_msg_decode_command(buf, len, &c, &reason) != ARMCTL_OK)
        return reject(g, reason);
    if (armctl_msg_check_command(&c, g->ndof, &reason) != ARMCTL_OK)
        return reject(g, reason);
    if (g->have && c.seq <= g->newest.seq) {
        if (c.seq == g->newest.seq && c.state_seq == g->newest.state_seq) {
            g->duplicates++;
            return ARMSIM_CMD_DUPLICATE;
        }
        /* a lower seq is a restarted daemon only after a watchdog's silence */
        if (now_us - g->newest_wall_us < g->watchdog_us)
            return reject(g, ARMCTL_MSG_ORDER);
    }
    if (awaited_state_seq >= 0 && c.state_seq != awaited_state_seq)
        return reject(g, ARMCTL_MSG_STALE);
    g->newest = c;
    g->newest_wall_us = now_us;
    g->have = 1;
    g->applied++;
    return ARMSIM_CMD_ACCEPTED;
}

void armsim_cmd_status(const armsim_cmd_gate *g, int64_t now_us, armlcm_driver_status_t *m)
{
    m->command_seq = g->have ? g->newest.seq : -1;
    m->command_state_seq = g->have ? g->newest.state_seq : -1;
    m->command_age_us = g->have ? now_us - g->newest_wall_us : -1;
    m->commands_applied = g->applied;
    m->commands_duplicate = g->duplicates;
    m->rejected_size = g->rejected[ARMCTL_MSG_SIZE];
    m->rejected_fingerprint = g->rejected[ARMCTL_MSG_FINGERPRINT];
    m->rejected_joint_count = g->rejected[ARMCTL_MSG_JOINT_COUNT];
    m->rejected_nonfinite = g->rejected[ARMCTL_MSG_NONFINITE];
    m->rejected_range = g->rejected[ARMCTL_MSG_RANGE];
    m->rejected_stale = g->rejected[ARMCTL_MSG_STALE];
    m->rejected_invalid = g->rejected[ARMCTL_MSG_INVALID];
    m->rejected_order = g->rejected[ARMCTL_MSG_ORDER];
    m->rejected_auth = g->rejected[ARMCTL_MSG_AUTH];
    m->last_reject_reason = (int8_t)g->last_reason;
}
