"""armsim features beyond the driver contract, one scenario per run (inside
tests/netns-run; test_armsim_features.py runs them and asserts):

    armsim_features.py SCENARIO ARMSIM OUTDIR

  hand       jaco2: fingers held at their reference pose while the arm moves;
             hand_t open / position / hold-ref followed; bad or old hand_t
             rejected and counted
  sim        ur5: SIM reset (back to rest, a new seq, same utime), an external
             wrench changes the motion and reset clears it (a rerun is bit
             identical), markers drawn into --snapshot, --record frames,
             bad SIM rejected
  model_file a URDF model through codegen's converter, default prefix from
             the file name
  gravity    ur5, jaco2: answered with the generated g(q), the arm stays put

Every scenario steps armsim in lockstep with HOLD answers (its safe action),
so the runs are deterministic. Prints one JSON line with what it measured.
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import zlib

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "support"))   # mj22 (tests/conftest.py does it for pytest)
import conformance  # noqa: E402  (its Wire: the test's side of the wire)
import mj22  # noqa: E402

from armctl import msgs  # noqa: E402

C = msgs.command_t
REPO = HERE.parents[1]


class Session:
    def __init__(self, armsim, arm, prefix, extra=()):
        self.w = conformance.Wire(os.environ["LCM_DEFAULT_URL"], prefix)
        self.prefix = prefix
        self.proc = subprocess.Popen([armsim, "--arm", arm, "--clock", "lockstep", "--quiet"]
                                     + (["--prefix", prefix] if prefix else []) + list(extra))
        self.seq = msgs.client_seq0()
        assert self.w.pump(15, lambda: self.w.states and self.w.drivers), "armsim did not start"
        self.n = self.w.state().n

    def step(self, k, mode=C.MODE_HOLD, tau=None):
        for _ in range(k):
            s = self.w.state()
            self.w.send(self.w.command(self.n, tau or [0.0] * self.n, mode=mode, state=s))
            assert self.w.pump(2.0, lambda: self.w.state().seq == s.seq + 1), "no step"
        return self.w.state()

    def fresh_driver(self):
        """A DRIVER published after the newest state."""
        seq = self.w.state().seq
        self.w.drivers.clear()
        self.w.pump(1.0, lambda: self.w.driver() is not None and self.w.driver().state_seq == seq)
        return self.w.driver()

    def publish(self, kind, msg, seq=None):
        if seq is None:
            self.seq += 1
            seq = self.seq
        msg.seq = seq
        self.w.lc.publish(f"{self.prefix}_{kind}", msg.encode())
        self.w.pump(0.02)

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()


def hand_msg(mode, q=None):
    h = msgs.hand_t()
    h.mode = mode
    h.q = [0.0] * msgs.hand_t.NMAX
    if q is not None:
        h.n = len(q)
        h.q[:len(q)] = q
    return h


def maxdiff(a, b):
    return max(abs(x - y) for x, y in zip(a, b))


def scenario_hand(armsim, out):
    m = mj22.Model(str(REPO / "sim" / "models" / "jaco2.xml"))
    chain = set(m.arm_dofs(m.field("site_bodyid").ravel()[m.id("site", "EE")]))
    hand = [j for j in range(m.njnt) if int(m.field("jnt_dofadr").ravel()[j]) not in chain]
    qpos0, rng = m.field("qpos0").ravel(), m.field("jnt_range").reshape(-1, 2)
    adr = m.field("jnt_qposadr").ravel()
    ref = [float(qpos0[adr[j]]) for j in hand]
    opened = [float(r[0] if abs(r[0] - q) > abs(r[1] - q) else r[1]) for q, r in
              ((qpos0[adr[j]], rng[j]) for j in hand)]
    s = Session(armsim, "jaco2", "HANDT")
    r = {"n": s.n, "n_hand": s.w.driver().n_hand, "expected_n_hand": len(hand)}
    q0 = list(s.w.state().q[:s.n])
    s.step(300)
    d = s.fresh_driver()
    r["arm_moved"] = maxdiff(q0, s.w.state().q[:s.n])
    r["held_err"] = maxdiff(d.hand_q[:d.n_hand], ref)
    r["held_mode"] = d.hand_mode
    a0 = d.aux_applied
    s.publish("HAND", hand_msg(msgs.hand_t.MODE_OPEN))
    s.step(400)
    d = s.fresh_driver()
    r["open_err"] = maxdiff(d.hand_q[:d.n_hand], opened)
    r["open_mode"] = d.hand_mode
    r["open_applied"] = d.aux_applied - a0
    rj0 = d.aux_rejected
    bad = [0.0] * len(hand)
    bad[0] = float(rng[hand[0]][1]) + 0.5              # outside the joint's range
    s.publish("HAND", hand_msg(msgs.hand_t.MODE_POSITION, bad))
    s.publish("HAND", hand_msg(msgs.hand_t.MODE_POSITION, [0.0] * (len(hand) - 1)))  # wrong n
    s.publish("HAND", hand_msg(msgs.hand_t.MODE_CLOSE), seq=s.seq - 10)             # old seq
    s.publish("HAND", hand_msg(7))                                                  # bad mode
    mid = [float(0.5 * (rng[j][0] + rng[j][1])) for j in hand]
    s.publish("HAND", hand_msg(msgs.hand_t.MODE_POSITION, mid))
    s.step(400)
    d = s.fresh_driver()
    r["rejected"] = d.aux_rejected - rj0
    r["position_err"] = maxdiff(d.hand_q[:d.n_hand], mid)
    s.publish("HAND", hand_msg(msgs.hand_t.MODE_HOLD_REF))
    s.step(400)
    d = s.fresh_driver()
    r["back_err"] = maxdiff(d.hand_q[:d.n_hand], ref)
    r["back_mode"] = d.hand_mode
    r["rc"] = s.stop()
    return r


def read_png(path):
    """(w, h, rows of RGB bytes) of a PNG written by sim/render/armsim_png.c (filter 0)."""
    data = pathlib.Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h = int.from_bytes(body[:4], "big"), int.from_bytes(body[4:8], "big")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = 1 + 3 * w
    return w, h, [raw[i * stride + 1:(i + 1) * stride] for i in range(h)]


def red_pixels(path):
    w, h, rows = read_png(path)
    return sum(1 for row in rows for i in range(0, 3 * w, 3)
               if row[i] > 180 and row[i + 1] < 70 and row[i + 2] < 70)


def sim_msg(op):
    c = msgs.sim_command_t()
    c.op = op
    M = msgs.sim_command_t.MAX_MARKERS
    c.marker_kind = [0] * M
    c.marker_pos = [[0.0] * 3 for _ in range(M)]
    c.marker_to = [[0.0] * 3 for _ in range(M)]
    c.marker_radius = [0.0] * M
    c.marker_rgba = [[0.0] * 4 for _ in range(M)]
    c.wrench = [0.0] * 6
    return c


def scenario_sim(armsim, out):
    m = mj22.Model(str(REPO / "sim" / "models" / "ur5.xml"))
    rest = [float(x) for x in m.key_qpos("rest")]
    link = m.id("body", m.names("body")[-1])
    out = pathlib.Path(out)
    plain, marked, rec = out / "plain.png", out / "marked.png", out / "rec"
    r = {}
    s = Session(armsim, "ur5", "SIMT", ["--snapshot", str(plain)])
    s.step(20)
    r["plain_rc"] = s.stop()
    s = Session(armsim, "ur5", "SIMT", ["--snapshot", str(marked), "--record", str(rec), "--fps", "100"])
    r["start_is_rest"] = list(s.w.state().q[:s.n]) == rest
    s.step(100)
    before = s.w.state()
    s.publish("SIM", sim_msg(msgs.sim_command_t.OP_RESET))
    s.w.pump(1.0, lambda: s.w.state().seq == before.seq + 1)
    after = s.w.state()
    r["reset_new_seq"] = after.seq == before.seq + 1
    r["reset_same_utime"] = after.utime == before.utime
    r["reset_rest"] = list(after.q[:s.n]) == rest and not any(after.dq[:s.n])
    qa = list(s.step(100).q[:s.n])
    s.publish("SIM", sim_msg(msgs.sim_command_t.OP_RESET))
    s.w.pump(1.0, lambda: s.w.state().seq == after.seq + 101)
    w = sim_msg(msgs.sim_command_t.OP_WRENCH)
    w.wrench_body = link
    w.wrench = [0.0, 0.0, 80.0, 0.0, 0.0, 0.0]
    s.publish("SIM", w)
    qb = list(s.step(100).q[:s.n])
    s.publish("SIM", sim_msg(msgs.sim_command_t.OP_RESET))
    s.w.pump(0.2)
    qc = list(s.step(100).q[:s.n])
    r["wrench_effect"] = maxdiff(qa, qb)
    r["rerun_identical"] = qa == qc
    mk = sim_msg(msgs.sim_command_t.OP_MARKERS)
    mk.n_markers = 2
    mk.marker_pos[0] = [0.0, 0.0, 0.4]
    mk.marker_radius[0] = 0.12
    mk.marker_rgba[0] = [1.0, 0.0, 0.0, 1.0]
    mk.marker_kind[1] = msgs.sim_command_t.MARKER_CAPSULE
    mk.marker_to[1] = [0.3, 0.3, 0.3]
    mk.marker_radius[1] = 0.02
    mk.marker_rgba[1] = [0.0, 1.0, 0.0, 0.5]
    a0 = s.fresh_driver()
    s.publish("SIM", mk)
    bad = sim_msg(msgs.sim_command_t.OP_WRENCH)
    bad.wrench_body = 0                      # the world
    s.publish("SIM", bad)
    s.publish("SIM", sim_msg(0))             # no op
    s.step(10)
    d = s.fresh_driver()
    r["sim_applied"] = d.aux_applied - a0.aux_applied
    r["sim_rejected"] = d.aux_rejected - a0.aux_rejected
    r["steps"] = d.steps
    r["marked_rc"] = s.stop()
    r["red_plain"] = red_pixels(plain) if plain.exists() else -1
    r["red_marked"] = red_pixels(marked) if marked.exists() else -1
    frames = sorted(rec.glob("frame_*.png"))
    r["frames"] = len(frames)
    r["frame_size"] = read_png(frames[-1])[:2] if frames else None
    return r


def scenario_gravity(armsim, out):
    """Plant and model agree: armsim answered with the generated dynamics'
    g(q) (armctl.arms, from the same model file) holds the arm still; for the
    Jaco2 only because armsim holds its fingers rigid, as codegen assumes."""
    from armctl import arms
    r = {}
    for name in ("ur5", "jaco2"):
        arm = arms.load(name)
        s = Session(armsim, name, "GRAV" + name.upper())
        q0 = list(s.w.state().q[:s.n])
        for _ in range(1000):
            st = s.w.state()
            s.w.send(s.w.command(s.n, list(arm.g(st.q[:s.n])), state=st))
            assert s.w.pump(2.0, lambda: s.w.state().seq == st.seq + 1), "no step"
        r[name] = {"drift": maxdiff(q0, s.w.state().q[:s.n]), "t": s.w.state().utime / 1e6,
                   "rc": s.stop()}
    return r


def main():
    scenario, armsim, out = sys.argv[1], sys.argv[2], sys.argv[3]
    if scenario == "model_file":
        # no --prefix: the default is the file name in capitals, UR5E
        conformance_prefix = "UR5E"
        s = Session.__new__(Session)
        s.w = conformance.Wire(os.environ["LCM_DEFAULT_URL"], conformance_prefix)
        s.prefix = conformance_prefix
        s.proc = subprocess.Popen([armsim, "--arm", str(REPO / "sim" / "models" / "ur5e.urdf"),
                                   "--clock", "lockstep", "--quiet"])
        started = s.w.pump(30, lambda: s.w.states and s.w.drivers)
        r = {"started": bool(started), "n": s.w.state().n if s.w.states else -1,
             "driver_n": s.w.driver().n if s.w.drivers else -1}
        s.n = r["n"]
        if started:
            r["steps_ok"] = s.step(5).seq == 5
        r["rc"] = s.stop()
    else:
        r = {"hand": scenario_hand, "sim": scenario_sim, "gravity": scenario_gravity}[scenario](armsim, out)
    print(json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
