#!/bin/sh
# `make bench`'s two_host_state_to_command: bench_daemon's rtt mode (a STATE
# published -> the COMMAND answering it received, through armctld in lockstep,
# ur5, OSC running a target), run twice in the same invocation: in one
# namespace (tests/netns-run) and across the veth of tests/netns-pair
# (bench_daemon in A, armctld in B through armctld-in-b). Prints one line with
# both figures; the single-namespace one is the baseline (vs=).
#   tests/twohost/bench_rtt.sh BENCH_DAEMON ARMCTLD N
set -eu
[ $# -eq 3 ] || { echo "usage: tests/twohost/bench_rtt.sh BENCH_DAEMON ARMCTLD N" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
bd=$(readlink -f "$1") d=$(readlink -f "$2") n=$3
# median_us p99_us n of bench_daemon's daemon_state_to_command_udpm line
fig() {
    awk '/^bench: daemon_state_to_command_udpm / { for (i = 3; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
         print f["median_us"], f["p99_us"], f["n"]; found = 1 } END { exit !found }'
}
one=$("$here/../netns-run" "$bd" rtt "$d" "$n" | fig) || { echo "bench_rtt: single namespace run failed" >&2; exit 1; }
two=$(ARMCTL_TWOHOST_ARMCTLD=$d "$here/../netns-pair" "$bd" rtt "$here/armctld-in-b" "$n" -- sleep 600 | fig) ||
    { echo "bench_rtt: two-namespace run failed" >&2; exit 1; }
set -- $one $two
awk -v m1="$1" -v p1="$2" -v m2="$4" -v p2="$5" -v n="$6" 'BEGIN {
    printf "bench: two_host_state_to_command median_us=%.1f p99_us=%.1f vs=single_ns_state_to_command " \
           "vs_median_us=%.1f vs_p99_us=%.1f ratio=%.2f added_us=%.1f n=%d link=veth ttl=1\n",
           m2, p2, m1, p1, m1 / m2, m2 - m1, n }'
