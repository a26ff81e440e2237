"""C <-> Python round trip of every armlcm type over LCM (udpm).

Run it inside the private network namespace, with the C peer as argument:
    tests/netns-run .venv/bin/python tests/lcm/udpm_roundtrip.py build/bin/lcm_peer
It starts the peer (protocol in tests/lcm/lcm_peer.c), sends every type
Python -> C (the peer checks each field and echoes the decoded message back),
receives every type C -> Python, checks each field, and prints one JSON line
{"c2py": {...}, "echo": {...}, "peer_rc": N, "peer_out": "..."}. Exit code 0
iff everything matched. Every wait is bounded (TIMEOUT seconds).
"""
import json
import os
import pathlib
import select
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import lcmfill  # noqa: E402

import lcm  # noqa: E402
from armctl import msgs  # noqa: E402

TIMEOUT = 10.0


def main():
    peer_path = sys.argv[1]
    url = os.environ.get("LCM_DEFAULT_URL", "")
    if not url.startswith("udpm://"):
        print("udpm_roundtrip: LCM_DEFAULT_URL is not udpm://; run me inside tests/netns-run",
              file=sys.stderr)
        return 2
    specs = lcmfill.all_types()
    names = sorted(specs)                      # same order as lcmfill_types[] in C
    lc = lcm.LCM(url)
    got = {"c2py": {}, "echo": {}}
    ready = []

    def on_data(channel, data):
        kind, name = channel.split("_", 1)
        key = "c2py" if kind == "C2PY" else "echo"
        if name in got[key]:
            return
        try:
            m = msgs.decode(msgs.TYPES[name], data)
        except msgs.DecodeError as e:
            got[key][name] = f"decode error: {e}"
            return
        seed = (1000 if key == "c2py" else 2000) + names.index(name)
        diff = lcmfill.differences(specs[name], m, lcmfill.fill(msgs.TYPES[name], specs[name], seed))
        got[key][name] = "ok" if not diff else "; ".join(diff[:3])

    for n in names:
        lc.subscribe(f"C2PY_{n}", on_data)
        lc.subscribe(f"ECHO_{n}", on_data)
    lc.subscribe("READY", lambda ch, data: ready.append(1))

    peer = subprocess.Popen([peer_path, str(int(TIMEOUT * 1000))], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        t0 = time.monotonic()
        fd = lc.fileno()

        def pump(until):
            while not until() and time.monotonic() - t0 < TIMEOUT:
                r, _, _ = select.select([fd], [], [], 0.05)
                if r:
                    lc.handle()

        pump(lambda: ready)
        if ready:
            for i, n in enumerate(names):
                lc.publish(f"PY2C_{n}", lcmfill.fill(msgs.TYPES[n], specs[n], 2000 + i).encode())
            lc.publish("GO", b"")
        pump(lambda: len(got["c2py"]) == len(names) and len(got["echo"]) == len(names))
        try:
            out, _ = peer.communicate(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            peer.kill()
            out, _ = peer.communicate()
    finally:
        if peer.poll() is None:
            peer.kill()
            peer.wait()
    result = {"types": names, "ready": bool(ready), "c2py": got["c2py"], "echo": got["echo"],
              "peer_rc": peer.returncode, "peer_out": out}
    print(json.dumps(result))
    ok = (peer.returncode == 0 and all(got[k].get(n) == "ok" for k in got for n in names))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
