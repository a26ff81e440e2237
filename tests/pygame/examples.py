"""Run every tools/examples/pygame example (headless, lockstep), JOBS at a
time, each under its own prefix, and print one JSON line {name: its JSON
line, with wall_s}. Run inside tests/netns-run.

    examples.py OUT_DIR [JOBS]

The examples bound themselves by simulated time, so running several at once
changes only the wall time, not their results."""
import json
import os
import pathlib
import subprocess
import sys
import time

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "tools" / "examples" / "pygame"


def main():
    out_dir = pathlib.Path(sys.argv[1])
    jobs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    names = sorted(p.stem for p in EXAMPLES.glob("*.py") if not p.name.startswith("_"))
    todo, running, results = list(names), {}, {}
    while todo or running:
        while todo and len(running) < jobs:
            n = todo.pop(0)
            # its own multicast port: udpm delivers every packet of a group and port
            # to every LCM instance on it, which filters channels in user space, so
            # examples sharing one would wake each other's processes 4000 times a second
            env = dict(os.environ, LCM_DEFAULT_URL=f"udpm://239.255.76.67:{7700 + len(results) + len(running)}?ttl=0")
            running[n] = (time.monotonic(), subprocess.Popen(
                [sys.executable, str(EXAMPLES / f"{n}.py"), "--out", str(out_dir)],
                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env))
        for n, (t0, p) in list(running.items()):
            if p.poll() is None:
                continue
            so, se = p.communicate()
            try:
                r = json.loads(so.strip().splitlines()[-1])
            except (ValueError, IndexError):
                r = {"error": f"no JSON line (exit {p.returncode})"}
            r.update(wall_s=time.monotonic() - t0, exit=p.returncode, stderr=se[-800:])
            results[n] = r
            del running[n]
        time.sleep(0.05)
    print(json.dumps(results))


if __name__ == "__main__":
    main()
