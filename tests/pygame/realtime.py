"""The plant in the realtime clock with the viewer drawing (its own process):
over SECONDS of wall time, how many of the 1 kHz STATEs were published
(from STATE seq) and received, and the viewer's frame rate. Run inside
tests/netns-run; prints one JSON line.

    realtime.py ARM SECONDS [PLANT OPTIONS, e.g. --sched-fifo 10]"""
import json
import re
import select
import signal
import subprocess
import sys
import time

import lcm

from armctl import msgs


def main():
    arm, seconds = sys.argv[1], float(sys.argv[2])
    lc = lcm.LCM()
    got = []
    # as little work per message as possible (seq is bytes 16..24 after the
    # fingerprint and utime; decoded and checked after the window)
    lc.subscribe("RT_STATE", lambda ch, d: got.append((time.monotonic(), d)))
    p = subprocess.Popen([sys.executable, "-m", "armctl_pygame.main", "--plant", arm, "--prefix", "RT",
                          "--clock", "realtime", "--view", "--quiet"] + sys.argv[3:], stderr=subprocess.PIPE, text=True)
    out = {}
    try:
        t_end = time.monotonic() + 15
        while not got and time.monotonic() < t_end:
            if select.select([lc.fileno()], [], [], 0.05)[0]:
                lc.handle()
        time.sleep(1.0)      # let the viewer start drawing (it imports pygame, loads the arm)
        while select.select([lc.fileno()], [], [], 0)[0]:
            lc.handle()     # drain what queued meanwhile: the window starts now
        got.clear()
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:
            if select.select([lc.fileno()], [], [], 0.05)[0]:
                lc.handle()
    finally:
        p.send_signal(signal.SIGTERM)
        err = p.communicate(timeout=20)[1]
    got = [(t, msgs.decode(msgs.state_t, d).seq) for t, d in got]
    if len(got) < 2:
        out["error"] = f"{len(got)} states; {err[-500:]}"
    else:
        wall = got[-1][0] - got[0][0]
        span = got[-1][1] - got[0][1]
        out.update(wall_s=wall, published=span + 1, expected=wall * 1000 + 1,
                   published_fraction=(span + 1) / (wall * 1000 + 1),
                   received_fraction=len({s for _, s in got}) / (span + 1))
    m = re.search(r"(\d+) frames, ([\d.]+) fps", err)
    out["viewer_fps"] = float(m.group(2)) if m else None
    out["viewer_frames"] = int(m.group(1)) if m else None
    out["rc"] = p.returncode
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
