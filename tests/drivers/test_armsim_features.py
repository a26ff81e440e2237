"""armsim's own features (tests/drivers/armsim_features.py, inside the
private network namespace): the held and commanded hand, SIM reset / wrench
/ markers, --snapshot and --record, a URDF model, and the CLI's errors."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
ARMSIM = BUILD / "bin" / "armsim"


def scenario(name, tmp_path):
    assert ARMSIM.exists(), f"{ARMSIM} not built; run make"
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    proc = subprocess.run(
        [str(REPO / "tests" / "netns-run"), sys.executable, str(REPO / "tests" / "drivers" / "armsim_features.py"),
         name, str(ARMSIM), str(tmp_path)],
        capture_output=True, text=True, timeout=120, env=env, cwd=str(REPO))
    assert proc.returncode == 0 and proc.stdout.strip(), (proc.stdout, proc.stderr)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_hand_held_and_commanded(tmp_path):
    r = scenario("hand", tmp_path)
    assert r["n"] == 6 and r["n_hand"] == r["expected_n_hand"] == 6, r
    # the arm swings (safe action: zero torque + damping) while the fingers stay put
    assert r["arm_moved"] > 0.02, r
    assert r["held_err"] < 1e-3 and r["held_mode"] == 1, r          # HAND_HELD
    assert r["open_applied"] == 1 and r["open_mode"] == 2, r       # HAND_COMMANDED
    assert r["open_err"] < 1e-2 and r["position_err"] < 1e-2, r
    assert r["rejected"] == 4, r      # out of range, wrong n, old seq, bad mode
    assert r["back_err"] < 1e-3 and r["back_mode"] == 1, r
    assert r["rc"] == 0


def test_sim_reset_wrench_markers_record(tmp_path):
    r = scenario("sim", tmp_path)
    assert r["start_is_rest"] and r["reset_new_seq"] and r["reset_same_utime"] and r["reset_rest"], r
    assert r["wrench_effect"] > 1e-3, r          # the wrench changed the motion ...
    assert r["rerun_identical"], r               # ... and reset cleared it (bit-identical rerun)
    assert r["sim_applied"] == 1 and r["sim_rejected"] == 2, r
    assert r["plain_rc"] == 0 and r["marked_rc"] == 0, r
    assert r["red_plain"] == 0 and r["red_marked"] > 200, r      # the red marker is drawn
    # 100 fps of simulated time over steps * 1 ms, the first frame at t = 0
    assert r["frames"] == r["steps"] // 10 + 1, r
    assert r["frame_size"] == [640, 480], r


def test_model_file_default_prefix(tmp_path):
    r = scenario("model_file", tmp_path)
    assert r == {"started": True, "n": 6, "driver_n": 6, "steps_ok": True, "rc": 0}, r


@pytest.mark.parametrize("args, message", [
    ([], "--arm is required"),
    (["--arm", "nosucharm"], "no shipped arm 'nosucharm'"),
    (["--arm", "/nonexistent/x.xml"], "no such model file"),
    (["--arm", "ur5", "--clock", "fast"], "--clock must be realtime or lockstep"),
    (["--arm", "ur5", "--dt", "abc"], "is not a finite number"),
    (["--arm", "ur5", "--dt", "0"], "--dt must be in"),
    (["--arm", "ur5", "--watchdog-ms", "nan"], "is not a finite number"),
    (["--arm", "ur5", "--fps", "-1"], "--fps must be in"),
    (["--arm", "ur5", "--bogus", "1"], "unknown option '--bogus'"),
    (["--arm"], "--arm needs a value"),
])
def test_cli_errors(args, message):
    # refused before LCM is created: no network namespace needed
    p = subprocess.run([str(ARMSIM)] + args, capture_output=True, text=True, timeout=10)
    assert p.returncode == 2 and message in p.stderr, p.stderr


def test_help_documents_every_option():
    p = subprocess.run([str(ARMSIM), "--help"], capture_output=True, text=True, timeout=10)
    assert p.returncode == 0
    for opt in ("--arm", "--prefix", "--clock", "--dt", "--lcm-url", "--watchdog-ms", "--snapshot",
                "--record", "--fps", "--damping", "--duration"):
        assert opt in p.stdout, opt


def test_bad_model_file_is_an_error(tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text("<mujoco><worldbody><body><joint/></body></worldbody></mujoco>")
    p = subprocess.run([str(ARMSIM), "--arm", str(bad)], capture_output=True, text=True, timeout=10)
    assert p.returncode == 2 and "armsim:" in p.stderr, p.stderr


def test_realtime_record_never_blocks_the_tick(tmp_path):
    # realtime: frames come from a render thread; a frame it cannot take in
    # time is dropped and counted, and the run keeps its simulated length
    rec = tmp_path / "rec"
    env = dict(os.environ)
    env.pop("LCM_DEFAULT_URL", None)
    p = subprocess.run([str(REPO / "tests" / "netns-run"), str(ARMSIM), "--arm", "ur5", "--duration", "0.5",
                        "--record", str(rec), "--fps", "20"], capture_output=True, text=True, timeout=30, env=env)
    assert p.returncode == 0, p.stderr
    frames = len(list(rec.glob("frame_*.png")))
    line = [ln for ln in p.stderr.splitlines() if "recorded" in ln][0]
    dropped = int(line.split("(")[1].split()[0])
    assert frames >= 3 and frames + dropped == 11, line    # t = 0, 0.05, ..., 0.5
    assert "exit after 500 steps" in p.stderr, p.stderr


def test_generated_gravity_holds_the_simulated_arm(tmp_path):
    # plant and model from the same file agree; the Jaco2 only because its
    # fingers are held rigid (free distal fingers drift by hundredths of a rad)
    r = scenario("gravity", tmp_path)
    assert r["ur5"]["t"] == r["jaco2"]["t"] == 1.0, r
    assert r["ur5"]["drift"] < 1e-9, r
    assert r["jaco2"]["drift"] < 1e-5, r
    assert r["ur5"]["rc"] == r["jaco2"]["rc"] == 0, r


def test_record_makes_an_mp4_when_ffmpeg_is_on_path(tmp_path):
    # this machine has no ffmpeg: a stand-in on PATH records how armsim calls it
    fake = tmp_path / "fakebin"
    fake.mkdir()
    (fake / "ffmpeg").write_text('#!/bin/sh\necho "$@" > "$FFMPEG_ARGS"\n'
                                 'for a in "$@"; do last="$a"; done\necho mp4 > "$last"\n')
    (fake / "ffmpeg").chmod(0o755)
    rec = tmp_path / "rec"
    env = dict(os.environ, PATH=f"{fake}:{os.environ['PATH']}", FFMPEG_ARGS=str(tmp_path / "args"))
    env.pop("LCM_DEFAULT_URL", None)
    p = subprocess.run([str(REPO / "tests" / "netns-run"), str(ARMSIM), "--arm", "ur5", "--duration", "0.2",
                        "--record", str(rec), "--fps", "10"], capture_output=True, text=True, timeout=30, env=env)
    assert p.returncode == 0, p.stderr
    assert (rec / "armsim.mp4").read_text() == "mp4\n"
    args = (tmp_path / "args").read_text().split()
    assert args[args.index("-framerate") + 1] == "10"
    assert args[args.index("-i") + 1] == f"{rec}/frame_%06d.png"
    assert len(list(rec.glob("frame_*.png"))) >= 1
