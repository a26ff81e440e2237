"""The driver's side, seen from namespace A (next to armsim), while the link
may be down: started by scenarios.py through `tests/netns-pair --exec a`.

    observer.py PREFIX

Records, with their CLOCK_MONOTONIC receive times, every <P>_DRIVER message
(mode, cause, watchdog trips, last trip time, commands applied) and every
change of "STATE.tau is exactly zero" (armsim reports the applied torque:
zero while it takes its safe action). Prints it all as one JSON line on
SIGTERM and exits 0. It only listens."""
import json
import select
import signal
import sys
import time

import lcm

from armctl import msgs

P = sys.argv[1]
lc = lcm.LCM()
drivers, tau_zero, states = [], [], [0]
stop = [False]


def on_driver(ch, data):
    d = msgs.decode(msgs.driver_status_t, data)
    drivers.append([time.monotonic(), d.mode, d.safe_cause, d.watchdog_trips, d.last_trip_wall_us,
                    d.commands_applied, d.watchdog_us])


def on_state(ch, data):
    s = msgs.decode(msgs.state_t, data)
    states[0] += 1
    zero = all(x == 0.0 for x in s.tau[:s.n])
    if not tau_zero or tau_zero[-1][1] != zero:
        tau_zero.append([time.monotonic(), zero, s.seq])


lc.subscribe(P + "_DRIVER", on_driver)
lc.subscribe(P + "_STATE", on_state)
signal.signal(signal.SIGTERM, lambda *a: stop.__setitem__(0, True))
print("ready", flush=True)
while not stop[0]:
    try:
        if select.select([lc.fileno()], [], [], 0.05)[0]:
            lc.handle()
    except InterruptedError:
        pass
print(json.dumps({"drivers": drivers, "tau_zero": tau_zero, "states": states[0]}), flush=True)
