"""armctld (issue 13): its command line and config files here; everything on
the wire runs scenarios.py inside tests/netns-run against armsim, one fresh
network namespace per scenario (EXPECTED lists every check a scenario must
make, so one that stopped running fails)."""
import json
import os
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("ARMCTL_BUILD", REPO / "build"))
ARMCTLD = BUILD / "bin" / "armctld"
EXAMPLES = sorted((REPO / "core" / "daemon" / "examples").glob("*.conf"))

REACH = {"status_first", "idle_before_target", "info_published", "reached_status", "reached_within_3s",
         "reached_fk", "status_x_is_ee", "path_accepted", "path_followed", "path_deviation_reported",
         "path_end_fk", "orient_path_followed", "no_rejections", "sigterm_exit_0", "no_undecodable"}
SLIDING = {"status_first", "info_sliding_gains", "orientation_target_invalid", "task_reached_within_3s", "task_fk",
           "joint_reached_within_3s", "joint_state", "path_followed", "gains_set_sliding", "reaches_with_new_gains", "no_faults"}
ALLOC = {"alloc_report", "alloc_window_zero", "alloc_interposer_counts", "alloc_run_did_work"}
REASONS = ("size", "fingerprint", "joint_count", "nonfinite", "range", "stale", "invalid", "order")
EXPECTED = {
    ("reach", "ur5"): REACH,
    ("reach", "jaco2"): REACH,
    ("malformed",): {"running", "no_mode_change", "valid_ones_accepted", "last_reject_channel",
                     "still_reaches", "obstacles_in_info", "daemon_alive"} | {"counted_" + r for r in REASONS},
    ("control",): {"running", "stop_stopped", "stop_hold_commands", "resume_running", "resume_reaches",
                   "switch_joint", "joint_target_reached", "task_target_invalid_for_joint", "joint_fk",
                   "switch_osc_holds", "switch_torque_step_limited", "torque_changes", "switch_floating_idle",
                   "floating_rejects_targets", "all_torques_limited", "all_torques_saturated_finite",
                   "lockstep_stale_hold", "sigterm_final_hold"},
    ("stale",): {"running", "rt_tick_rate", "rt_stats_consistent", "rt_commands_answer_states", "stale_hold",
                 "stale_age_window", "hold_commands", "restart_running", "fault_latched",
                 "new_session_accepted", "reaches_after_restart", "clear_fault", "driver_watchdog_trip",
                 "driver_trip_time"},
    ("faults",): {"one_command_per_state", "duplicate_same_bytes", "idle_gravity_compensation",
                  "within_margin_no_fault", "out_of_limits_hold", "needs_clear_fault",
                  "recovers_after_n_fresh_ticks", "torque_ramped_in", "fault_cleared", "restart_too_soon_order",
                  "stale_without_states", "new_session_accepted", "stale_recovers_by_itself"},
    ("userarm",): {"info_user_model", "user_arm_reaches", "model_differs"},
    ("twoarms",): {"reached_ur5", "reached_jaco2", "own_prefix_ur5", "own_prefix_jaco2"},
    ("sliding", "ur5"): SLIDING,
    ("sliding", "jaco2"): SLIDING,
    ("obstacles",): {"plain_run_enters_sphere", "plain_run_reaches", "obstacles_in_info", "avoid_every_state_checked",
                     "avoid_segments_outside", "avoid_gets_near", "avoid_no_faults"},
    ("slideswitch",): {"running", "switch_sliding_while_moving", "sliding_holds", "switch_osc_while_moving",
                       "osc_holds", "torque_step_limited", "rate_limit_binds", "no_faults"},
    ("alloc", "lockstep"): ALLOC,
    ("alloc", "realtime"): ALLOC,
}


def run_scenario(*args, timeout=120):
    env = dict(os.environ, ARMCTL_BUILD=str(BUILD))
    env.pop("LCM_DEFAULT_URL", None)
    proc = subprocess.run([str(REPO / "tests" / "netns-run"), sys.executable,
                           str(REPO / "tests" / "daemon" / "scenarios.py")] + list(args),
                          capture_output=True, text=True, timeout=timeout, env=env, cwd=str(REPO))
    assert proc.stdout.strip(), f"no output; rc={proc.returncode} stderr={proc.stderr[-2000:]}"
    return proc, json.loads(proc.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("scenario", sorted(EXPECTED), ids=lambda s: "-".join(s))
def test_scenario(scenario):
    assert ARMCTLD.exists(), f"{ARMCTLD} not built; run make"
    proc, result = run_scenario(*scenario)
    failed = [c for c in result["checks"] if not c[1]]
    assert not failed, (failed, result["figures"])
    names = {c[0] for c in result["checks"]}
    assert names == EXPECTED[scenario], sorted(names ^ EXPECTED[scenario])
    print(scenario, result["figures"])
    assert proc.returncode == 0


def armctld(*args, timeout=20):
    return subprocess.run([str(ARMCTLD)] + list(args), capture_output=True, text=True, timeout=timeout)


def test_help_documents_every_option_and_default_gains():
    p = armctld("--help")
    assert p.returncode == 0
    for opt in ("--arm", "--controller", "--prefix", "--clock", "--rate", "--lcm-url", "--config", "--kp",
                "--ko", "--kv", "--ki", "--vmax", "--null-damping-kv", "--null-rest-kp", "--null-rest-kv",
                "--rest-q", "--rest-mask", "--joint-kp", "--joint-kv", "--ctrlr-dof", "--tau-max",
                "--tau-rate-max", "--stale-ms", "--recovery-ticks", "--ramp-ticks", "--limit-margin",
                "--max-overruns", "--sched-fifo", "--mlock", "--duration", "--jitter-histogram", "--quiet",
                "--sliding-kd", "--sliding-lambda", "--sliding-damping", "--obstacle-threshold", "--obstacle-gain",
                "--obstacle-max", "--obstacles-in-null-space", "--joint-limits", "--joint-limits-tau",
                "--joint-limits-gradient"):
        assert opt in p.stdout, opt
    assert "kp 100, ko 100, kv 20" in p.stdout
    assert "(default 10; 0 = off)" in p.stdout          # Damping kv
    assert "Joint controller stiffness (default 100)" in p.stdout
    assert "Sliding gain on the surface s (default 160" in p.stdout
    assert "Sliding surface bandwidth lambda (default 5" in p.stdout
    assert "inertia (default)" in p.stdout


@pytest.mark.parametrize("args,says", [
    (["--arm", "ur5", "--kp", "-1"], "--kp: '-1' is not a finite number >= 0"),
    (["--arm", "ur5", "--kp", "nan"], "--kp: 'nan'"),
    (["--arm", "ur5", "--bogus", "1"], "unknown option '--bogus'"),
    (["--arm", "ur5", "--clock", "fast"], "--clock must be realtime or lockstep, not 'fast'"),
    (["--arm", "ur5", "--controller", "pid"], "--controller must be osc, joint, sliding or floating"),
    (["--arm", "ur5", "--sliding-kd", "-3"], "--sliding-kd: '-3' is not a finite number >= 0"),
    (["--arm", "ur5", "--sliding-damping", "matrix"], "--sliding-damping must be inertia or scalar, not 'matrix'"),
    (["--arm", "ur5", "--obstacle-threshold", "0"], "--obstacle-threshold: '0' is not a distance > 0"),
    (["--arm", "ur5", "--joint-limits-tau", "inf"], "--joint-limits-tau: 'inf'"),
    (["--arm", "ur5", "--rate", "0"], "--rate: '0'"),
    (["--arm", "ur5", "--ctrlr-dof", "xq"], "--ctrlr-dof"),
    (["--arm", "ur5", "--tau-max", "1,2"], "--tau-max has 2 values, ur5 has 6 joints"),
    (["--arm", "ur5", "--tau-max", "500"], "above the model's limit"),
    (["--arm", "ur5", "--rest-q", "0,0"], "--rest-q has 2 angles, ur5 has 6 joints"),
    (["--arm", "ur5", "--stale-ms", "0"], "--stale-ms: '0'"),
    (["--arm", "ur5", "--kp"], "--kp needs a value"),
    (["--arm", "nosuch"], "no shipped arm of that name"),
    (["--arm", "/nonexistent/x.xml"], "cannot read the model file"),
    (["--kp", "1"], "--arm is required"),
    (["--arm", "ur5", "stray"], "unexpected argument 'stray'"),
])
def test_bad_options_say_what_is_wrong(args, says):
    p = armctld(*args)
    assert p.returncode == 2, p.stderr
    assert says in p.stderr, p.stderr


def test_not_an_arm_library(tmp_path):
    so = tmp_path / "libfoo.so"
    so.write_bytes(b"not an elf")
    p = armctld("--arm", str(so))
    assert p.returncode == 2 and "cannot load" in p.stderr, p.stderr
    # a real shared library without a descriptor
    other = BUILD / "libarmctl.so"
    link = tmp_path / "libur5.so"
    link.symlink_to(other)
    p = armctld("--arm", str(link))
    assert p.returncode == 2 and "has no descriptor ur5_model" in p.stderr, p.stderr


def test_shipped_arm_library_by_path():
    p = armctld("--arm", str(BUILD / "arms" / "ur5" / "libur5.so"), "--lcm-url", "memq://",
                "--duration", "0.02")
    assert p.returncode == 0, p.stderr
    assert "ur5 (6 joints" in p.stderr


@pytest.mark.parametrize("conf", EXAMPLES, ids=lambda p: p.name)
def test_example_configs_run(conf):
    # memq: in-process only; a short realtime run proves the file is complete and valid
    p = armctld("--config", str(conf), "--lcm-url", "memq://", "--duration", "0.05")
    assert p.returncode == 0, p.stderr
    assert "controller " + conf.stem in p.stderr, p.stderr


def test_examples_cover_every_controller():
    assert {p.stem for p in EXAMPLES} == {"osc", "joint", "sliding", "floating"}


@pytest.mark.parametrize("text,says", [
    ("[armctld]\nkp=abc\n", "key kp: --kp: 'abc'"),
    ("[armctld]\nbogus=1\n", "key bogus: unknown option '--bogus'"),
    ("[armctl]\nkp=1\n", "unknown group [armctl]"),
    ("not a key file\n", "--config"),
])
def test_bad_config_files(tmp_path, text, says):
    f = tmp_path / "bad.conf"
    f.write_text(text)
    p = armctld("--arm", "ur5", "--config", str(f))
    assert p.returncode == 2 and says in p.stderr, p.stderr


def test_command_line_overrides_config(tmp_path):
    f = tmp_path / "c.conf"
    f.write_text("[armctld]\narm=nosuch\nrate=100\n")
    # the file's arm is replaced by the command line's, wherever --config is
    p = armctld("--arm", "ur5", "--config", str(f), "--lcm-url", "memq://", "--duration", "0.05")
    assert p.returncode == 0, p.stderr
    assert "at 100 Hz" in p.stderr
    p = armctld("--config", str(f), "--lcm-url", "memq://", "--duration", "0.05")
    assert p.returncode == 2 and "nosuch" in p.stderr


def test_jitter_histogram(tmp_path):
    h = tmp_path / "jitter.txt"
    p = armctld("--arm", "ur5", "--lcm-url", "memq://", "--duration", "0.2", "--jitter-histogram", str(h))
    assert p.returncode == 0, p.stderr
    lines = h.read_text().splitlines()
    assert lines[0].startswith("# armctld wake-up jitter") and "ticks" in lines[0]
    ticks = int(lines[0].rsplit("ticks ", 1)[1])
    counts = [tuple(map(int, l.split())) for l in lines[1:]]
    assert sum(c for _, c in counts) == ticks > 100
    assert all(0 <= b < 20000 for b, _ in counts)


def test_sched_fifo_not_permitted_is_a_warning(nobody_copy):
    # RLIMIT_RTPRIO 0 makes SCHED_FIFO unavailable to an unprivileged process;
    # as root, run as nobody (root would ignore the limit), from copies nobody can
    # reach wherever the checkout is
    import resource
    exe, arm = str(ARMCTLD), "ur5"
    if os.geteuid() == 0:
        exe, arm = map(str, nobody_copy(ARMCTLD, BUILD / "arms" / "ur5" / "libur5.so"))
    cmd = [exe, "--arm", arm, "--lcm-url", "memq://", "--duration", "0.05", "--sched-fifo", "10"]
    if os.geteuid() == 0:
        cmd = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"] + cmd
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=20,
                       preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_RTPRIO, (0, 0)))
    assert p.returncode == 0, p.stderr
    assert "warning: SCHED_FIFO 10 not permitted" in p.stderr, p.stderr
    assert "exit after" in p.stderr


def _arm_against_header(tmp_path, edit, tag):
    """libur5.so of the generated ur5.c compiled against a copy of model.h changed by edit
    (what a stale or foreign build of an arm holds), in its own directory."""
    header = (REPO / "core" / "include" / "armctl" / "model.h").read_text()
    changed = edit(header)
    assert changed != header
    inc = tmp_path / ("inc_" + tag) / "armctl"
    inc.mkdir(parents=True)
    (inc / "model.h").write_text(changed)
    out = tmp_path / tag
    out.mkdir()
    so = out / "libur5.so"
    subprocess.run(["cc", "-std=c99", "-O0", "-fPIC", "-shared", "-I", str(inc.parent),
                    "-I", str(BUILD / "arms" / "ur5"), "-o", str(so), str(BUILD / "arms" / "ur5" / "ur5.c"),
                    "-lm"], check=True, timeout=120)
    return so


def _bump(text):
    old = "#define ARMCTL_MODEL_ABI_VERSION 2\n"
    assert old in text
    return text.replace(old, "#define ARMCTL_MODEL_ABI_VERSION 7\n")


def _grow(text):
    # same version, a field added at the end (what forgetting the bump looks like)
    return text.replace("\n} armctl_model;", "\n    double added_later;\n} armctl_model;", 1)


@pytest.mark.parametrize("tag,edit,says", [
    ("bumped", _bump, "version 7, struct_size"),
    ("grown", _grow, "expects version 2"),
])
def test_descriptor_of_another_abi_is_refused(tmp_path, tag, edit, says):
    """The dlopen loader checks abi_version / struct_size before reading anything else."""
    import ctypes
    so = _arm_against_header(tmp_path, edit, tag)
    p = armctld("--arm", str(so), "--lcm-url", "memq://", "--duration", "0.02")
    assert p.returncode == 2, p.stderr
    assert "another armctl_model ABI" in p.stderr and says in p.stderr and "ur5_model" in p.stderr, p.stderr
    # the numbers it names are the library's own and this build's
    lib = ctypes.CDLL(str(so))
    ver, size = (ctypes.c_int * 2).in_dll(lib, "ur5_model")
    assert f"version {ver}, struct_size {size} bytes" in p.stderr, (ver, size, p.stderr)
    subprocess.run(["cc", "-x", "c", "-std=c99", "-I", str(REPO / "core" / "include"), "-o",
                         str(tmp_path / "sz"), "-"], input='#include <stdio.h>\n#include "armctl/model.h"\n'
                        'int main(void){printf("%d", (int)sizeof(armctl_model));return 0;}\n', text=True,
                        check=True, capture_output=True)
    ours = subprocess.run([str(tmp_path / "sz")], capture_output=True, text=True, check=True).stdout
    assert f"expects version 2, {ours} bytes" in p.stderr, p.stderr
    assert (tag == "grown") == (int(ours) != size) and (tag == "bumped") == (ver == 7)


def test_descriptor_of_this_abi_loads(tmp_path):
    """The same build route with this model.h unchanged loads: the refusal above is the ABI's."""
    so = _arm_against_header(tmp_path, lambda t: t + "\n", "same")
    p = armctld("--arm", str(so), "--lcm-url", "memq://", "--duration", "0.02")
    assert p.returncode == 0, p.stderr
    assert "ur5 (6 joints" in p.stderr
