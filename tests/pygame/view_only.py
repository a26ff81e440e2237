"""--view-only: armsim's UR5 (lockstep, no daemon: it re-publishes its first
STATE, so the arm stays at its start pose) watched by armctl-pygame
--view-only --plant ur5 --plane xz --snapshot PNG. Prints one JSON line with
the STATE's q the snapshot must show. Run inside tests/netns-run.

    view_only.py PNG"""
import json
import os
import pathlib
import signal
import subprocess
import sys

import lcm

from armctl import msgs

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))


def main():
    png = sys.argv[1]
    sim = subprocess.Popen([str(BUILD / "bin" / "armsim"), "--arm", "ur5", "--prefix", "UR5V", "--clock", "lockstep",
                            "--quiet"])
    out = {}
    try:
        lc = lcm.LCM()
        got = []
        lc.subscribe("UR5V_STATE", lambda ch, d: got.append(msgs.decode(msgs.state_t, d)))
        while not got and lc.handle_timeout(15000) > 0:
            pass
        out["q"] = list(got[-1].q[:got[-1].n]) if got else None
        v = subprocess.run([sys.executable, "-m", "armctl_pygame.main", "--view-only", "--plant", "ur5", "--prefix",
                            "UR5V", "--plane", "xz", "--snapshot", png, "--duration", "1.5"],
                           capture_output=True, text=True, timeout=60)
        out["viewer_rc"], out["viewer_stderr"] = v.returncode, v.stderr[-400:]
    finally:
        sim.send_signal(signal.SIGTERM)
        out["sim_rc"] = sim.wait(10)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
