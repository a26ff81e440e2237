"""The pygame plant with a key (issue 21): its STATEs carry a valid MAC, and
its COMMAND gate (armsim_cmd.c, through libpygame_gate.so) applies only
COMMANDs signed with the key. Realtime plant; the test's process plays the
attacker and, last, the keyed controller. Run inside tests/netns-run; prints
one JSON line {"checks": [[name, ok, detail], ...]} and exits 0 iff all pass.

    auth.py KEYFILE OTHER_KEYFILE

Phases, each counted exactly in the plant's DRIVER (rejected_auth,
commands_applied):
  A  N unsigned, well-formed full-torque COMMANDs -> all rejected, none
     applied, the plant stays in its safe action and the arm does not move;
  B  N signed with another key -> all rejected;
  C  N signed with the key -> all applied (the arm moves);
  D  C's N signed COMMANDs replayed byte for byte -> all rejected."""
import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tests" / "drivers"))

from conformance import D, Wire  # noqa: E402

from armctl import auth  # noqa: E402

import stop_procs  # noqa: E402

PREFIX = "PGAUTH"
N = 100


def main():
    key, other = sys.argv[1], sys.argv[2]
    url = os.environ.get("LCM_DEFAULT_URL", "")
    if not url.startswith("udpm://"):
        sys.exit("auth.py: run inside tests/netns-run")
    checks = []

    def check(name, ok, detail=""):
        checks.append([name, bool(ok), str(detail)])

    plant = subprocess.Popen([sys.executable, "-m", "armctl_pygame.main", "--plant", "threejoint", "--prefix",
                              PREFIX, "--key", key, "--quiet"], stderr=subprocess.PIPE, text=True)
    ch_cmd = PREFIX + "_COMMAND"
    try:
        w = Wire(url, PREFIX)
        w.pump(10.0, until=lambda: len(w.states) >= 50 and w.driver() is not None)
        check("plant runs", len(w.states) >= 50, f"{len(w.states)} states")
        mine, theirs = auth.Auth.from_file(key), auth.Auth.from_file(other)
        raw = [s[2] for s in w.states[-20:]]
        check("STATE signed with the key", all(mine.accept(PREFIX + "_STATE", r) for r in raw), mine.counts)
        check("STATE fails another key", not any(theirs.accept(PREFIX + "_STATE", r) for r in raw), theirs.counts)
        q0 = np.array(w.state().q[:3])
        tau = [50.0, -50.0, 50.0]

        def stream(signer, record=None):
            for _ in range(N):
                w.pump(0.001)
                data = w.command(3, tau, state=w.state()).encode()
                if signer is not None:
                    data = signer.sign(ch_cmd, data)
                if record is not None:
                    record.append(data)
                w.send_raw(data)
            w.pump(0.3)   # the DRIVER at 10 Hz has caught up
            return w.driver()

        d = stream(None)
        check("A unsigned: all rejected as auth", d.rejected_auth == N, d.rejected_auth)
        check("A unsigned: none applied", d.commands_applied == 0, d.commands_applied)
        check("A unsigned: safe action, no command yet",
              d.mode == D.MODE_SAFE and d.safe_cause == D.CAUSE_NO_COMMAND, (d.mode, d.safe_cause))
        moved = float(np.max(np.abs(np.array(w.state().q[:3]) - q0)))
        check("A unsigned: the arm did not move", moved < 1e-9, moved)
        d = stream(theirs)
        check("B other key: all rejected", d.rejected_auth == 2 * N, d.rejected_auth)
        check("B other key: none applied", d.commands_applied == 0, d.commands_applied)
        signed = []
        d = stream(mine, signed)
        check("C the key: all applied", d.commands_applied == N and d.rejected_auth == 2 * N,
              (d.commands_applied, d.rejected_auth))
        moved = float(np.max(np.abs(np.array(w.state().q[:3]) - q0)))
        check("C the key: the arm moved", moved > 1e-3, moved)
        check("C then silence: watchdog safe action", d.mode == D.MODE_SAFE and d.safe_cause == D.CAUSE_WATCHDOG,
              (d.mode, d.safe_cause))
        for data in signed:
            w.pump(0.001)
            w.send_raw(data)
        w.pump(0.3)
        d = w.driver()
        check("D replay: all rejected", d.rejected_auth == 3 * N, d.rejected_auth)
        check("D replay: none applied", d.commands_applied == N, d.commands_applied)
        check("D replay: still safe", d.mode == D.MODE_SAFE, d.mode)
        check("wire: every message decoded", not w.bad, w.bad[:3])
    finally:
        rc = stop_procs.stop([plant])[0]
        err = plant.stderr.read()
    check("plant exits 0", rc == 0, err[-400:])
    print(json.dumps({"checks": checks}))
    return 0 if all(c[1] for c in checks) else 1


if __name__ == "__main__":
    sys.exit(main())
