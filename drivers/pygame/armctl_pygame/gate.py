"""COMMAND acceptance rules, the Python mirror of drivers/mujoco/armsim_cmd.c
(lcmtypes/README.md "Sequence numbers" and "Lockstep"): checked decoding
(armctl.msgs.decode: size, fingerprint), then msg_check's command rules (mode,
joint count, finite torque), then order / duplicate / stale."""
import math

from armctl import msgs

C = msgs.command_t
ACCEPTED, DUPLICATE, REJECTED = 1, 0, -1
REASONS = ("size", "fingerprint", "joint_count", "nonfinite", "range", "stale", "invalid", "order")


class Gate:
    def __init__(self, ndof, watchdog_us):
        self.ndof = ndof
        self.watchdog_us = watchdog_us
        self.newest = None          # the newest applied command_t
        self.newest_wall_us = 0
        self.applied = 0
        self.duplicates = 0
        self.rejected = dict.fromkeys(REASONS, 0)
        self.last_reason = 0

    def _reject(self, reason):
        self.rejected[reason] += 1
        self.last_reason = REASONS.index(reason) + 1   # ARMCTL_MSG_* (0 is OK)
        return REJECTED

    def offer(self, data, now_us, awaited_state_seq=-1):
        try:
            c = msgs.decode(C, data)
        except msgs.DecodeError as e:
            return self._reject(e.reason)
        if c.mode not in (C.MODE_HOLD, C.MODE_TORQUE):
            return self._reject("invalid")
        if not (1 <= c.n <= C.NMAX and c.n == self.ndof):
            return self._reject("joint_count")
        if c.mode == C.MODE_TORQUE and not all(math.isfinite(x) for x in c.tau[:c.n]):
            return self._reject("nonfinite")
        if self.newest is not None and c.seq <= self.newest.seq:
            if c.seq == self.newest.seq and c.state_seq == self.newest.state_seq:
                self.duplicates += 1
                return DUPLICATE
            # a lower seq is a restarted daemon only after a watchdog's silence
            if now_us - self.newest_wall_us < self.watchdog_us:
                return self._reject("order")
        if awaited_state_seq >= 0 and c.state_seq != awaited_state_seq:
            return self._reject("stale")
        self.newest = c
        self.newest_wall_us = now_us
        self.applied += 1
        return ACCEPTED

    def fill_status(self, m, now_us):
        have = self.newest is not None
        m.command_seq = self.newest.seq if have else -1
        m.command_state_seq = self.newest.state_seq if have else -1
        m.command_age_us = now_us - self.newest_wall_us if have else -1
        m.commands_applied = self.applied
        m.commands_duplicate = self.duplicates
        for r in REASONS:
            setattr(m, "rejected_" + r, self.rejected[r])
        m.last_reject_reason = self.last_reason
