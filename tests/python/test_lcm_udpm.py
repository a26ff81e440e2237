"""Every armlcm type round-trips C -> Python and Python -> C over LCM udpm.

The whole exchange runs inside ONE private network namespace
(tests/netns-run), so nothing is ever sent on the host network: the Python
driver tests/lcm/udpm_roundtrip.py starts the C peer build/bin/lcm_peer
inside it. Every field of every type carries a distinct non-trivial value
(tests/lcm/lcmfill.py and lcm_fill.c compute the same ones), and both sides
compare every field exactly. Bounded: the driver and the peer stop after 10 s,
this test kills everything after 60 s.
"""
import json
import os
import pathlib
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
PEER = BUILD / "bin" / "lcm_peer"


def test_udpm_roundtrip_every_type_c_and_python():
    assert PEER.exists(), f"{PEER} not built; run make"
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)  # netns-run sets the namespace's URL
    proc = subprocess.run(
        [str(REPO / "tests" / "netns-run"), sys.executable,
         str(REPO / "tests" / "lcm" / "udpm_roundtrip.py"), str(PEER)],
        capture_output=True, text=True, timeout=60, env=env, cwd=str(REPO))
    assert proc.stdout.strip(), f"no output; rc={proc.returncode} stderr={proc.stderr}"
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    names = result["types"]
    assert sorted(names) == ["arm_info_t", "command_t", "control_t", "driver_status_t",
                             "gains_t", "hand_t", "obstacles_t", "path_request_t",
                             "sim_command_t", "state_t", "status_t", "target_t"]
    assert result["ready"], result
    # C -> Python: Python decoded what C filled
    assert result["c2py"] == {n: "ok" for n in names}, result
    # Python -> C: the C peer checked every field ...
    for n in names:
        assert f"peer: {n} ok" in result["peer_out"], result["peer_out"]
    # ... and what it decoded and re-encoded came back identical
    assert result["echo"] == {n: "ok" for n in names}, result
    assert result["peer_rc"] == 0
    assert proc.returncode == 0, proc.stderr
