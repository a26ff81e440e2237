"""The viewer of armctl-pygame: draws any arm's STATE over LCM (links, joints,
the newest TARGET on the wire with its orientation, the planned path of the
newest PATH (pathview.py: re-planned from the request, with the daemon's
current step from STATUS), obstacles from the daemon's INFO, time, mode and
fault from STATUS) as a projection on a plane, and turns mouse clicks into
TARGETs (armctl.client).

It runs in its own process (armctl-pygame --view starts it next to the plant),
so drawing never slows the plant. Headless (SDL_VIDEODRIVER=dummy, the default
without $DISPLAY) it draws the same frames; --snapshot writes the last one as a
PNG on exit, --record DIR every frame.

Input: click = TARGET at that point, ctrlr_dof the plane's two axes; arrow keys
(left/right) with a target add the orientation angle about the plane's normal
(ctrlr_dof + gamma, as abr_control's force_osc_xyg); shift+click moves the
nearest obstacle of INFO's list there (or adds one), over OBSTACLES; space
toggles STOP / RESUME; q or Esc quits."""
import argparse
import os
import signal
import sys
import threading
import time

import numpy as np

AXES = {"x": 0, "y": 1, "z": 2}
SIZE = (640, 640)
BG, LINK, JOINT, EE, TARGET, OBST, TEXT = ((255, 255, 255), (40, 90, 200), (30, 30, 30), (0, 160, 0),
                                           (220, 30, 30), (255, 170, 0), (0, 0, 0))
PATH, SETPOINT = (150, 150, 150), (200, 0, 200)   # planned path, its current row


def choose_plane(arm):
    """The two world axes along which the arm's frames spread most (a planar arm's plane)."""
    rng = np.random.default_rng(0)
    pts = []
    for _ in range(64):
        q = arm.q_rest + rng.uniform(-1.5, 1.5, arm.ndof)
        pts += [arm.Tx(f, q) for f in arm.frames]
    spread = np.ptp(np.array(pts), axis=0)
    a, b = sorted(np.argsort(spread)[-2:])
    return "xyz"[a] + "xyz"[b]


def reach(arm):
    rng = np.random.default_rng(1)
    r = 0.0
    for _ in range(64):
        q = arm.q_rest + rng.uniform(-3, 3, arm.ndof)
        r = max(r, max(float(np.linalg.norm(arm.Tx(f, q))) for f in arm.frames))
    return max(r, 1e-3)


class View:
    """World <-> pixel mapping on the plane (u, v) = world axes (a, b); v points up."""

    def __init__(self, arm, plane):
        self.a, self.b = AXES[plane[0]], AXES[plane[1]]
        self.normal = 3 - self.a - self.b
        self.scale = 0.45 * min(SIZE) / reach(arm)   # px per m: the whole reach fits
        self.c = (SIZE[0] / 2, SIZE[1] / 2)

    def px(self, p):
        return (int(round(self.c[0] + self.scale * p[self.a])), int(round(self.c[1] - self.scale * p[self.b])))

    def world(self, pix):
        p = np.zeros(3)
        p[self.a] = (pix[0] - self.c[0]) / self.scale
        p[self.b] = (self.c[1] - pix[1]) / self.scale
        return p


class Viewer:
    def __init__(self, arm, prefix, plane=None, snapshot=None, record=None, click=None, fps=30.0,
                 ready=None, key=None):
        import pygame
        from armctl import auth, client, msgs
        self.pg = pygame
        self.msgs = msgs
        self.arm = arm
        self.plane = plane or choose_plane(arm)
        self.view = View(arm, self.plane)
        self.snapshot, self.record = snapshot, record
        self.click = click          # world point to click at once the first STATE is drawn
        self.fps = fps
        import lcm
        lc = lcm.LCM()
        # key: the client signs what the viewer sends and drops unauthenticated
        # STATE/STATUS; the TARGET and PATH it draws pass the same check
        self.client = client.Client(prefix, lc=lc, key=key)   # its thread handles lc
        # the newest task TARGET on the wire, whoever sent it (a script, the CLI, us)
        lc.subscribe(msgs.channel(prefix, "target"), auth.guard(self.client.auth, self._on_target))
        # the newest PATH request on the wire, re-planned (pathview.py)
        lc.subscribe(msgs.channel(prefix, "path"), auth.guard(self.client.auth, self._on_path))
        self.target = None          # world point of the newest TARGET or PATH target on the wire
        self.target_dir = None      # its controlled orientation: the hand's x axis, world
        self.path = None            # (seq, rows n x 3) of the newest PATH, or (seq, None, why)
        self.ready = ready          # file to create once listening and a STATE is drawn
        self.gamma = 0.0
        self.stopped = False
        self.stop = False
        self.frames = 0
        self.t_first = None
        self.sent = []              # (what, ok or error text) of requests, for --verbose
        self.chain = [f for f, k in zip(arm.frames, arm.frame_kinds) if k in ("joint", "site")]
        pygame.init()
        self.screen = pygame.display.set_mode(SIZE)
        pygame.display.set_caption(f"armctl-pygame {arm.name} ({prefix})")
        self.font = pygame.font.Font(None, 22)

    def _on_target(self, channel, data):
        try:
            t = self.msgs.decode(self.msgs.target_t, data)
        except self.msgs.DecodeError:
            return
        if t.kind == t.KIND_TASK and all(np.isfinite(t.position)):
            # an orientation-only target (force_osc_g) has no point to mark
            self.target = np.array(t.position, dtype=float) if any(t.ctrlr_dof[:3]) else None
            self.target_dir = self._hand_axis(t) if any(t.ctrlr_dof[3:]) else None
            self.path = None        # a TARGET replaces a path in progress

    def _hand_axis(self, t):
        from armctl import transformations as tf
        if t.orient_repr == t.ORIENT_QUAT:
            m = tf.quaternion_matrix(t.quat)
        elif t.orient_repr == t.ORIENT_EULER:
            m = tf.euler_matrix(*t.euler, axes=self.msgs.EULER_AXES[t.euler_axes])
        else:
            return None
        return np.asarray(m)[:3, 0]

    def _on_path(self, channel, data):
        from .pathview import plan
        try:
            r = self.msgs.decode(self.msgs.path_request_t, data)
        except self.msgs.DecodeError:
            return
        st, _ = self.client.latest("STATE")
        try:
            if st is None or st.n != self.arm.ndof:
                raise ValueError("no STATE of this arm yet")
            rows = plan(r, self.arm, np.array(st.q[:self.arm.ndof]))
            self.path = (r.seq, rows, None)
        except Exception as e:   # a request the daemon rejects too: nothing to draw
            self.path = (r.seq, None, str(e))
        self.target = np.array(r.target_position, dtype=float)
        self.target_dir = None

    # ---- requests go through armctl.client in a thread: its acks never stall drawing
    def _request(self, what, fn):
        def go():
            try:
                fn()
                self.sent.append((what, "ok"))
            except Exception as e:   # a rejected or unacknowledged request: shown, not fatal
                self.sent.append((what, str(e)))
        threading.Thread(target=go, daemon=True).start()

    def send_target(self, p):
        self.target = p
        dof = [0] * 6
        dof[self.view.a] = dof[self.view.b] = 1
        if self.gamma:
            dof[3 + self.view.normal] = 1
            abg = [0.0, 0.0, 0.0]
            abg[self.view.normal] = self.gamma
            self._request("target", lambda: self.client.send_target(p.tolist(), abg=abg, ctrlr_dof=dof))
        else:
            self._request("target", lambda: self.client.send_target(p.tolist(), ctrlr_dof=dof))

    def move_obstacle(self, p):
        """The nearest obstacle of INFO's list (in the plane) moves to p, radius kept;
        without one, a 20 px obstacle is added."""
        info, _ = self.client.latest("INFO")
        obs = []
        if info is not None:
            o = info.obstacles
            obs = [list(o.center[i]) + [o.radius[i]] for i in range(o.n)]
        ab = [self.view.a, self.view.b]
        if obs:
            k = min(range(len(obs)), key=lambda i: np.linalg.norm(np.array(obs[i])[ab] - p[ab]))
            c = np.array(obs[k][:3])
            c[ab] = p[ab]       # the normal coordinate stays
            obs[k] = c.tolist() + [obs[k][3]]
        else:
            obs = [list(p) + [20.0 / self.view.scale]]
        self._request("obstacles", lambda: self.client.set_obstacles(obs))

    def toggle_stop(self):
        self.stopped = not self.stopped
        self._request("stop" if self.stopped else "resume",
                      self.client.stop if self.stopped else self.client.resume)

    def handle(self, ev):
        pg = self.pg
        if ev.type == pg.QUIT or (ev.type == pg.KEYDOWN and ev.key in (pg.K_ESCAPE, pg.K_q)):
            self.stop = True
        elif ev.type == pg.MOUSEBUTTONDOWN and ev.button == 1:
            p = self.view.world(ev.pos)
            if pg.key.get_mods() & pg.KMOD_SHIFT:
                self.move_obstacle(p)
            else:
                self.send_target(p)
        elif ev.type == pg.KEYDOWN and ev.key == pg.K_SPACE:
            self.toggle_stop()
        elif ev.type == pg.KEYDOWN and ev.key in (pg.K_LEFT, pg.K_RIGHT) and self.target is not None:
            self.gamma += 0.1 if ev.key == pg.K_LEFT else -0.1
            self.send_target(self.target)

    # ---- drawing
    def draw(self):
        pg, v, scr = self.pg, self.view, self.screen
        scr.fill(BG)
        st, _ = self.client.latest("STATE")
        status, _ = self.client.latest("STATUS")
        info, _ = self.client.latest("INFO")
        if info is not None:
            for i in range(info.obstacles.n):
                c, r = info.obstacles.center[i], info.obstacles.radius[i]
                pg.draw.circle(scr, OBST, v.px(c), max(2, int(r * v.scale)))
        lines = [f"{self.arm.name}  plane {self.plane}"]
        if self.path is not None:
            seq, rows, why = self.path
            if rows is not None and len(rows) > 1:
                pts = [v.px(r) for r in rows[::max(1, len(rows) // 400)]] + [v.px(rows[-1])]
                pg.draw.lines(scr, PATH, False, pts, 2)
            following = status is not None and status.path_seq == seq and status.path_steps > 0
            if following and rows is not None:
                pg.draw.circle(scr, SETPOINT, v.px(rows[min(status.path_step, len(rows) - 1)]), 5)
            lines.append(f"path {status.path_step}/{status.path_steps}" if following else
                         f"path {seq}: {why}" if why else "path (not followed)")
        elif status is not None and status.path_steps > 0:
            lines.append(f"path {status.path_step}/{status.path_steps} (request not seen)")
        if self.target is not None:
            x, y = v.px(self.target)
            pg.draw.line(scr, TARGET, (x - 8, y - 8), (x + 8, y + 8), 3)
            pg.draw.line(scr, TARGET, (x - 8, y + 8), (x + 8, y - 8), 3)
        if self.target_dir is not None:
            # the target orientation's hand axis, at the target point (or the hand)
            at = self.target if self.target is not None else (
                self.arm.Tx(self.arm.ee_frame, st.q) if st is not None and st.n == self.arm.ndof else None)
            d = np.array([self.target_dir[v.a], self.target_dir[v.b]])
            if at is not None and np.linalg.norm(d) > 1e-6:
                x, y = v.px(at)
                d = 30 * d / np.linalg.norm(d)
                pg.draw.line(scr, TARGET, (x, y), (int(x + d[0]), int(y - d[1])), 2)
        if st is not None and st.n == self.arm.ndof:
            pts = [v.px(np.zeros(3))] + [v.px(self.arm.Tx(f, st.q)) for f in self.chain]
            pg.draw.lines(scr, LINK, False, pts, 6)
            for p in pts[:-1]:
                pg.draw.circle(scr, JOINT, p, 7)
            pg.draw.circle(scr, EE, pts[-1], 6)
            lines.append(f"t {st.utime / 1e6:8.3f} s")
            if self.ready is not None:
                open(self.ready, "w").close()
                self.ready = None
        else:
            lines.append("waiting for STATE" if st is None else f"STATE has {st.n} joints, not {self.arm.ndof}")
        if status is not None:
            S = self.msgs.status_t
            mode = next((k[5:] for k in dir(S) if k.startswith("MODE_") and getattr(S, k) == status.mode), "?")
            fault = next((k[6:] for k in dir(S) if k.startswith("FAULT_") and getattr(S, k) == status.fault), "?")
            e = f"|e| {status.error_pos * 1e3:.1f} mm" + (f"  {status.error_orient:.3f} rad" if status.error_orient else "")
            lines.append(f"mode {mode}  fault {fault}  {e}")
        if self.t_first is not None and self.frames > 1:
            lines.append(f"{self.frames / (time.monotonic() - self.t_first):.0f} fps")
        for i, s in enumerate(lines):
            scr.blit(self.font.render(s, True, TEXT), (8, 8 + 20 * i))
        pg.display.flip()
        return st

    def save(self, path):
        self.pg.image.save(self.screen, path)

    def frame(self):
        """One frame: the queued input events, a drawing, --record's file, the
        injected click (after the first STATE). Returns the STATE drawn or None."""
        pg = self.pg
        for ev in pg.event.get():
            self.handle(ev)
        st = self.draw()
        if self.t_first is None:
            self.t_first = time.monotonic()
        self.frames += 1
        if self.record:
            self.save(os.path.join(self.record, f"frame{self.frames:06d}.png"))
        if self.click is not None and st is not None:
            # an injected click, as a user's: through pygame's event queue
            pos = self.view.px(self.click)
            pg.event.post(pg.event.Event(pg.MOUSEBUTTONDOWN, pos=pos, button=1))
            self.click = None
        return st

    def close(self):
        """--snapshot's file, then the client and pygame; returns the mean frame rate."""
        if self.snapshot:
            # stopped before the first STATE came (a short run, a slow start):
            # give it a moment, a lockstep plant re-publishes its state
            t_end = time.monotonic() + 1.0
            while self.client.latest("STATE")[0] is None and time.monotonic() < t_end:
                time.sleep(0.02)
            self.draw()
            self.save(self.snapshot)
        elapsed = time.monotonic() - (self.t_first or time.monotonic())
        self.client.close()
        self.pg.quit()
        return self.frames / elapsed if elapsed > 0 else 0.0

    def run(self, duration=0.0):
        """Frames at --fps until closed, q, a signal or `duration` wall seconds; the frame rate."""
        period = 1.0 / self.fps
        t0 = time.monotonic()
        nxt = t0
        while not self.stop and (duration <= 0 or time.monotonic() - t0 < duration):
            self.frame()
            nxt += period
            time.sleep(max(0.0, nxt - time.monotonic()))
        return self.close()


def headless_default():
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    os.environ.setdefault("SDL_AUDIODRIVER", "dummy")


def parse_point(s):
    try:
        v = [float(x) for x in s.split(",")]
    except ValueError:
        v = []
    if len(v) not in (2, 3) or not all(np.isfinite(v)):
        raise argparse.ArgumentTypeError(f"a point U,V (the plane's two axes, m), not {s!r}")
    return v


STOP = []   # a SIGTERM before the Viewer exists (a slow start) still stops it cleanly


def main(argv=None):
    signal.signal(signal.SIGTERM, lambda signum, frame: STOP.append(signum))
    signal.signal(signal.SIGINT, lambda signum, frame: STOP.append(signum))
    ap = argparse.ArgumentParser(prog="armctl-pygame-viewer", description=__doc__.split("\n\n")[0])
    ap.add_argument("--arm", required=True)
    ap.add_argument("--prefix")
    ap.add_argument("--plane", choices=("xy", "xz", "yz"))
    ap.add_argument("--snapshot")
    ap.add_argument("--record")
    ap.add_argument("--click", type=parse_point, help="inject one click at U,V once a STATE is drawn")
    ap.add_argument("--fps", type=float, default=30.0)
    ap.add_argument("--duration", type=float, default=0.0, help="wall seconds (0: until closed)")
    ap.add_argument("--ready", help="create this file once listening and a STATE is drawn")
    ap.add_argument("--key", help="authenticate (armctl.auth): sign what is sent, draw only authenticated messages")
    a = ap.parse_args(argv)
    headless_default()
    from .main import load_arm
    arm = load_arm(a.arm)
    if a.record:
        os.makedirs(a.record, exist_ok=True)
    try:
        v = Viewer(arm, (a.prefix or arm.name).upper(), a.plane, a.snapshot, a.record, None, a.fps, a.ready,
                   key=a.key)
    except ValueError as e:   # armctl.auth.KeyFileError: the file and the fault
        raise SystemExit(f"armctl-pygame-viewer: --key {a.key}: {e}") from None
    if a.click is not None:
        p = np.zeros(3)
        p[v.view.a], p[v.view.b] = a.click[0], a.click[1]
        v.click = p

    def on_signal(signum, frame):
        v.stop = True
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    v.stop = bool(STOP)
    driver = v.pg.display.get_driver()
    fps = v.run(a.duration)
    print(f"armctl-pygame viewer: {v.frames} frames, {fps:.1f} fps, SDL video driver {driver}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
