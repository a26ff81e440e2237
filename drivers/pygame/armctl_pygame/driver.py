"""The LCM side of the pygame plant: STATE out, COMMAND in, DRIVER status,
in the realtime or the lockstep clock, exactly as armsim does it
(lcmtypes/README.md; drivers/mujoco/armsim.c is the reference)."""
import select
import signal
import time

from armctl import msgs

from .gate import Gate

D = msgs.driver_status_t
C = msgs.command_t
DRIVER_PERIOD_US = 100000   # DRIVER at 10 Hz and on every change


def now_us():
    return time.monotonic_ns() // 1000


class Driver:
    """Owns a Plant and an lcm.LCM; run() until stopped or `duration` simulated seconds."""

    def __init__(self, plant, lc, prefix, lockstep=False, watchdog_ms=50.0, duration=0.0,
                 on_state=None, key=None):
        self.p = plant
        self.lc = lc
        self.lockstep = lockstep
        self.period_us = int(round(plant.dt * 1e6))
        self.watchdog_us = int(round(watchdog_ms * 1000))
        self.duration = duration
        self.on_state = on_state          # called with (seq, utime, q, dq) after each publish
        self.ch_state = msgs.channel(prefix, "state")
        self.ch_driver = msgs.channel(prefix, "driver")
        self.gate = Gate(plant.n, self.watchdog_us)
        if key is not None:   # COMMANDs authenticated by the gate's C, STATEs signed (ValueError: unusable key)
            self.gate.key(key, msgs.channel(prefix, "command"))
        self.seq = -1
        self.steps = 0
        self.utime = 0
        self.awaited = -1
        self.answered = False
        self.mode, self.cause = D.MODE_SAFE, D.CAUSE_NO_COMMAND
        self.trips = 0
        self.last_trip_wall = -1
        self.last_trip_utime = -1
        self.lockstep_timeouts = 0
        self.driver_seq = 0
        self.driver_last_us = 0
        self.stop = False
        self.state_msg = msgs.state_t()
        self.state_bytes = b""
        lc.subscribe(msgs.channel(prefix, "command"), self._on_command)

    # ---- messages: every one leaves through _publish and arrives through
    # _on_command. With a key, STATE is signed here (DRIVER, like armsim's,
    # is not an authenticated type) and the gate drops unauthenticated COMMANDs.
    def _publish(self, channel, data):
        if channel == self.ch_state:
            data = self.gate.sign(channel, data)
        self.lc.publish(channel, data)

    def _on_command(self, channel, data):
        v = self.gate.offer(data, now_us(), self.awaited if self.lockstep else -1)
        if v == self.gate.ACCEPTED and self.lockstep:
            self.answered = True

    def _encode_state(self):
        s = self.state_msg
        n = self.p.n
        pad = [0.0] * (msgs.state_t.NMAX - n)
        s.utime, s.seq, s.n = self.utime, self.seq, n
        s.q = [float(x) for x in self.p.q] + pad
        s.dq = [float(x) for x in self.p.dq] + pad
        s.has_tau = True
        s.tau = [float(x) for x in self.p.tau_applied] + pad
        self.state_bytes = s.encode()

    def publish_state(self, fresh=True):
        if fresh:
            self._encode_state()
        self._publish(self.ch_state, self.state_bytes)
        if self.on_state is not None and fresh:
            self.on_state(self.seq, self.utime, self.p.q.copy(), self.p.dq.copy())

    def publish_driver(self, now):
        m = D()
        m.utime = self.utime
        m.seq = self.driver_seq
        self.driver_seq += 1
        m.clock = D.CLOCK_LOCKSTEP if self.lockstep else D.CLOCK_REALTIME
        m.n = self.p.n
        m.n_hand = 0
        m.period_us = self.period_us
        m.watchdog_us = self.watchdog_us
        m.mode = self.mode
        m.safe_cause = self.cause
        m.hand_mode = D.HAND_NONE
        m.hand_q = [0.0] * 8
        m.state_seq = self.seq
        m.state_utime = self.utime if self.seq >= 0 else -1
        m.steps = self.steps
        self.gate.fill_status(m, now)
        m.aux_applied = 0
        m.aux_rejected = 0
        m.watchdog_trips = self.trips
        m.last_trip_wall_us = self.last_trip_wall if self.trips else -1
        m.last_trip_utime = self.last_trip_utime if self.trips else -1
        m.lockstep_timeouts = self.lockstep_timeouts
        self._publish(self.ch_driver, m.encode())
        self.driver_last_us = now

    def set_mode(self, mode, cause, now):
        if (mode, cause) != (self.mode, self.cause):
            self.mode, self.cause = mode, cause
            self.publish_driver(now)

    def drain(self):
        fd = self.lc.fileno()
        while select.select([fd], [], [], 0)[0]:
            self.lc.handle()

    # ---- stepping
    def _done(self):
        return self.duration > 0 and self.steps * self.p.dt >= self.duration - 0.5 * self.p.dt

    def step_and_publish(self, tau):
        self.p.step(tau)
        self.steps += 1
        self.utime = int(round(self.steps * self.p.dt * 1e6))
        self.seq += 1
        self.publish_state()

    def realtime_action(self, now):
        g = self.gate
        if g.newest is None:
            self.set_mode(D.MODE_SAFE, D.CAUSE_NO_COMMAND, now)
            return None
        if now - g.newest_wall_us >= self.watchdog_us:
            if self.cause != D.CAUSE_WATCHDOG:
                self.trips += 1
                self.last_trip_wall = now
                self.last_trip_utime = self.utime
            self.set_mode(D.MODE_SAFE, D.CAUSE_WATCHDOG, now)
            return None
        if g.newest.mode != C.MODE_TORQUE:
            self.set_mode(D.MODE_SAFE, D.CAUSE_HOLD, now)
            return None
        self.set_mode(D.MODE_TORQUE, D.CAUSE_NONE, now)
        return g.newest.tau

    def run_realtime(self):
        period_ns = int(round(self.p.dt * 1e9))
        nxt = time.monotonic_ns()
        self.seq = 0
        self.publish_state()
        while not self.stop and not self._done():
            nxt += period_ns
            left = nxt - time.monotonic_ns()
            if left > 0:
                time.sleep(left / 1e9)
            if self.stop:
                break
            self.drain()
            now = now_us()
            tau = self.realtime_action(now)
            self.step_and_publish(tau)
            if now - self.driver_last_us >= DRIVER_PERIOD_US:
                self.publish_driver(now)
            # far behind (a stall): restart the deadlines rather than a catch-up burst
            if time.monotonic_ns() - nxt > 100 * period_ns:
                nxt = time.monotonic_ns()

    def run_lockstep(self):
        self.seq = 0
        self.awaited = 0
        self.publish_state()
        published_at = now_us()
        fd = self.lc.fileno()
        while not self.stop and not self._done():
            now = now_us()
            left_us = self.watchdog_us - (now - published_at)
            if left_us <= 0:
                # no answer in time: the very same state again
                self.lockstep_timeouts += 1
                self.publish_state(fresh=False)
                published_at = now
                self.publish_driver(now)
                continue
            if now - self.driver_last_us >= DRIVER_PERIOD_US:
                self.publish_driver(now)
            wait = min(left_us, DRIVER_PERIOD_US) / 1e6
            if select.select([fd], [], [], wait)[0]:
                self.lc.handle()
            if not self.answered:
                continue
            self.answered = False
            c = self.gate.newest
            torque = c.mode == C.MODE_TORQUE
            self.set_mode(D.MODE_TORQUE if torque else D.MODE_SAFE,
                          D.CAUSE_NONE if torque else D.CAUSE_HOLD, now_us())
            self.step_and_publish(c.tau if torque else None)
            self.awaited = self.seq
            published_at = now_us()

    def run(self):
        self.publish_driver(now_us())
        if self.lockstep:
            self.run_lockstep()
        else:
            self.run_realtime()
        now = now_us()
        if self.stop:
            # shutdown: the safe action (realtime: one more step), final state and status
            self.mode, self.cause = D.MODE_SAFE, D.CAUSE_SHUTDOWN
            if self.lockstep:
                self.publish_state(fresh=False)
            else:
                self.step_and_publish(None)
        self.publish_driver(now)

    def install_signals(self):
        def on_signal(signum, frame):
            self.stop = True
        signal.signal(signal.SIGINT, on_signal)
        signal.signal(signal.SIGTERM, on_signal)
