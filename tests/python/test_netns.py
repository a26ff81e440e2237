"""tests/netns-run: a private network namespace with only lo, or a refusal;
tests/netns-pair: two of them joined by a veth pair and nothing else.

These run real namespaces (root, or unprivileged user namespaces). Nothing
here touches the host's interfaces or routes; the tests check that too.
"""
import pathlib
import subprocess

NETNS = str(pathlib.Path(__file__).resolve().parents[1] / "netns-run")


def _run(*cmd, **kw):
    return subprocess.run(list(cmd), capture_output=True, text=True, timeout=30, **kw)


def _host_net():
    return _run("ip", "-o", "link", "show").stdout, _run("ip", "route").stdout, \
        _run("ip", "-o", "addr", "show", "dev", "lo").stdout


def test_only_lo_is_visible_and_host_is_unchanged():
    before = _host_net()
    out = _run(NETNS, "ip", "-o", "link", "show")
    assert out.returncode == 0, out.stderr
    names = [line.split(":")[1].strip() for line in out.stdout.splitlines()]
    assert names == ["lo"]
    assert "MULTICAST" in out.stdout and "UP" in out.stdout
    assert _host_net() == before


def test_multicast_route_and_lcm_url():
    out = _run(NETNS, "sh", "-c", 'ip route; echo "URL=$LCM_DEFAULT_URL"')
    assert out.returncode == 0, out.stderr
    assert "224.0.0.0/4 dev lo" in out.stdout
    assert "URL=udpm://239.255.76.67:7667?ttl=0" in out.stdout


def test_refuses_when_another_interface_is_visible():
    # Inside a throwaway namespace, add a veth pair, then run the wrapper's
    # inner half there: it must refuse (exit 99) and change nothing (the route
    # count and lo's flags stay as they were).
    script = (
        'ip link add va type veth peer name vb || exit 3; '
        'ip route > /tmp/.r1.$$; ip -o link show lo > /tmp/.l1.$$; '
        f'ARMCTL_NETNS_INNER=1 {NETNS} true; rc=$?; '
        'ip route > /tmp/.r2.$$; ip -o link show lo > /tmp/.l2.$$; '
        'cmp -s /tmp/.r1.$$ /tmp/.r2.$$ && cmp -s /tmp/.l1.$$ /tmp/.l2.$$ && same=1 || same=0; '
        'rm -f /tmp/.r1.$$ /tmp/.r2.$$ /tmp/.l1.$$ /tmp/.l2.$$; echo "rc=$rc same=$same"'
    )
    out = _run(NETNS, "sh", "-c", script)
    assert out.returncode == 0, out.stderr
    assert "rc=99 same=1" in out.stdout, out.stdout + out.stderr
    assert "refusing" in out.stderr


def test_usage_without_command():
    out = _run(NETNS)
    assert out.returncode == 2 and "usage" in out.stderr


def test_exit_status_is_the_commands():
    assert _run(NETNS, "sh", "-c", "exit 7").returncode == 7


# ---- tests/netns-pair: two namespaces joined by a veth pair, nothing else ----
import json
import os
import signal
import sys
import time

PAIR = str(pathlib.Path(__file__).resolve().parents[1] / "netns-pair")
PY = sys.executable


def _pair(cmd_a, cmd_b, **kw):
    return _run(PAIR, *cmd_a, "--", *cmd_b, **kw)


def _alive(marker):
    """Host pids whose command line contains marker (not this test's own)."""
    found = []
    for p in pathlib.Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if marker in (p / "cmdline").read_bytes().replace(b"\0", b" ").decode():
                    found.append(int(p.name))
            except OSError:
                pass
    return found


def _net_namespaces():
    """Every network namespace some host process is in."""
    out = set()
    for p in pathlib.Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                out.add(os.readlink(p / "ns" / "net"))
            except OSError:
                pass
    return out


DESCRIBE = ('echo "== $ARMCTL_PAIR_SIDE"; ip -o link show; '
            'echo routes; ip route show table all | grep -v "^local\\|^broadcast\\|^multicast\\|fe80\\|^::1\\|ff00" ; '
            'echo end; for ip in $PROBE; do ip route get $ip >/dev/null 2>&1 && echo "reach $ip"; done; '
            'ip route get 239.255.76.67; readlink /proc/self/ns/net')


def test_pair_topology_nothing_else_and_host_unchanged():
    before = _host_net()
    host_links = [l.split(":")[1].strip().split("@")[0] for l in before[0].splitlines()]
    host_addrs = [l.split()[3].split("/")[0] for l in _run("ip", "-o", "-4", "addr", "show").stdout.splitlines()
                  if not l.split()[3].startswith("127.")]
    env = dict(os.environ, DESCRIBE=DESCRIBE, PROBE=" ".join(host_addrs + ["8.8.8.8", "192.0.2.1", "10.0.0.1",
                                                                          "169.254.1.1", "169.254.22.5"]))
    out = _pair(["sh", "-c", 'echo "A: url=$LCM_DEFAULT_URL side=$ARMCTL_PAIR_SIDE"; sleep 10'],
                ["sh", "-c", 'echo "B: url=$LCM_DEFAULT_URL side=$ARMCTL_PAIR_SIDE"; '
                             'for s in a b; do $ARMCTL_PAIR --exec $s sh -c "$DESCRIBE"; done'], env=env)
    assert out.returncode == 0, out.stderr
    for s in "AB":
        assert f"{s}: url=udpm://239.255.76.67:7667?ttl=1 side={s.lower()}" in out.stdout
    a_part, b_part = out.stdout.split("== a\n")[1].split("== b\n")
    for side, part, me in (("a", a_part, "vpa"), ("b", b_part, "vpb")):
        links = [l.split(":")[1].strip().split("@")[0] for l in part.splitlines() if "link/" in l]
        assert links == ["lo", me], (side, links)
        routes = sorted(r.strip() for r in part.split("routes\n")[1].split("end\n")[0].splitlines() if r.strip())
        me_ip = "169.254.22.1" if side == "a" else "169.254.22.2"
        assert routes == [f"169.254.22.0/30 dev {me} proto kernel scope link src {me_ip}",
                          f"224.0.0.0/4 dev {me} scope link"], (side, routes)
        assert "reach " not in part, (side, part)          # no route to the host, or anywhere else
        assert f"239.255.76.67 dev {me}" in part
        assert not set(links) & (set(host_links) - {"lo"})  # the host's interfaces are invisible
    assert _host_net() == before                            # the host saw nothing (no veth, no route)
    ns = [l for l in out.stdout.splitlines() if l.startswith("net:[")]
    assert len(set(ns)) == 2 and not set(ns) & _net_namespaces()   # both gone with the pair


def test_pair_multicast_crosses_with_ttl1_only_and_link_down_up():
    pub = ("import lcm, sys, time\nlc = lcm.LCM(sys.argv[1] or None)\n"
           "while True:\n    try: lc.publish('PING', b'x')\n    except OSError: pass\n    time.sleep(0.005)\n")
    sub = ("import lcm, os, select, subprocess, sys, time, json\nlc = lcm.LCM(sys.argv[1] or None)\ngot = []\n"
           "lc.subscribe('PING', lambda c, d: got.append(1))\n"
           "def pump(s):\n    end = time.monotonic() + s\n    while time.monotonic() < end:\n"
           "        if select.select([lc.fileno()], [], [], 0.01)[0]: lc.handle()\n"
           "def n(s):\n    k = len(got); pump(s); return len(got) - k\n"
           "r = {'up': n(0.4)}\n"
           "for end in (sys.argv[2:]):\n"
           "    subprocess.run([os.environ['ARMCTL_PAIR'], '--link', end, 'down'], check=True); pump(0.05)\n"
           "    r['down_' + end] = n(0.3)\n"
           "    subprocess.run([os.environ['ARMCTL_PAIR'], '--link', end, 'up'], check=True)\n"
           "    r['again_' + end] = n(0.3)\n"
           "print(json.dumps(r))\n")
    out = _pair([PY, "-c", pub, ""], [PY, "-c", sub, "", "a", "b"])
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout.strip().splitlines()[-1])
    assert r["up"] > 10 and r["again_a"] > 10 and r["again_b"] > 10, r
    assert r["down_a"] == 0 and r["down_b"] == 0, r
    # ttl=0 (netns-run's URL) never leaves the namespace: nothing crosses
    url0 = "udpm://239.255.76.67:7667?ttl=0"
    out = _pair([PY, "-c", pub, url0], [PY, "-c", sub, url0])
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1])["up"] == 0


def test_pair_exec_runs_in_either_namespace():
    show = 'for s in a b; do $ARMCTL_PAIR --exec $s sh -c \'echo "$ARMCTL_PAIR_SIDE $(readlink /proc/self/ns/net)"\'; done; ' \
           'echo "self $(readlink /proc/self/ns/net)"'
    out = _pair(["sleep", "5"], ["sh", "-c", show])
    assert out.returncode == 0, out.stderr
    got = dict(l.split(" ", 1) for l in out.stdout.splitlines())
    assert got["b"] == got["self"] != got["a"]
    # outside a pair, and with a namespace that is not the one named: refused
    p = _run(PAIR, "--exec", "a", "true")
    assert p.returncode == 2 and "only inside a pair" in p.stderr
    p = _run(PAIR, "--exec", "a", "true", env=dict(os.environ, ARMCTL_PAIR_NS_A=f"{os.getpid()}:net:[1]"))
    assert p.returncode == 98 and "is gone" in p.stderr


def test_pair_exit_status_is_the_first_to_exit_and_everything_ends():
    m = f"98{os.getpid()}.5"
    out = _pair(["sh", "-c", f"sleep {m}1 & sleep {m}2"],
                ["sh", "-c", f"$ARMCTL_PAIR --exec a sleep {m}3 & sleep {m}4 & sleep 0.5; exit 4"])
    assert out.returncode == 4, out.stderr
    out2 = _pair(["sh", "-c", "exit 7"], ["sleep", f"{m}5"])
    assert out2.returncode == 7
    # a child killed by SIGKILL: its status (137), and its orphans end with the pair
    out3 = _pair(["sh", "-c", f"sleep {m}6 & kill -9 $$"], ["sleep", f"{m}7"])
    assert out3.returncode == 137
    assert _alive(m) == []


def test_pair_sigterm_is_graceful_and_sigkill_still_cleans_up():
    m = f"97{os.getpid()}.5"
    ready = 'echo ready; '
    p = subprocess.Popen([PAIR, "sh", "-c", f'trap "echo A-got-TERM; exit 0" TERM; sleep {m}1 & wait', "--",
                          "sh", "-c", ready + f"sleep {m}2"], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.2)
    p.send_signal(signal.SIGTERM)
    out, _ = p.communicate(timeout=20)
    assert p.returncode == 143 and "A-got-TERM" in out
    assert _alive(m) == []
    p = subprocess.Popen([PAIR, "sh", "-c", f'trap "" TERM; sleep {m}3', "--", "sh", "-c", ready + f"sleep {m}4"],
                         stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    assert len(_alive(m)) >= 2
    p.kill()                    # SIGKILL to the pair's outer process: the kernel ends the rest
    p.wait(10)
    end = time.monotonic() + 5
    while _alive(m) and time.monotonic() < end:
        time.sleep(0.05)
    assert _alive(m) == []


def test_pair_sigkill_after_grace_for_what_ignores_sigterm():
    m = f"96{os.getpid()}.5"
    t0 = time.monotonic()
    out = _run(PAIR, "sh", "-c", f'trap "" TERM; sleep {m}1', "--", "sh", "-c", "sleep 0.3; exit 3",
               env=dict(os.environ, ARMCTL_PAIR_GRACE_S="1"))
    assert out.returncode == 3 and "SIGKILL" in out.stderr
    assert 1.0 <= time.monotonic() - t0 < 10
    assert _alive(m) == []


def test_pair_refuses_when_not_fresh_and_changes_nothing():
    # Inside a throwaway namespace with a veth pair, each stage of netns-pair
    # must refuse (99) before creating anything: links and routes unchanged.
    for stage in ("a", "b"):
        script = (
            'ip link add va type veth peer name vb || exit 3; '
            'ip -o link > /tmp/.pl1.$$; ip route > /tmp/.pr1.$$; '
            f'ARMCTL_PAIR_STAGE={stage} {PAIR} true -- true < /dev/null; rc=$?; '
            'ip -o link > /tmp/.pl2.$$; ip route > /tmp/.pr2.$$; '
            'cmp -s /tmp/.pl1.$$ /tmp/.pl2.$$ && cmp -s /tmp/.pr1.$$ /tmp/.pr2.$$ && same=1 || same=0; '
            'rm -f /tmp/.pl1.$$ /tmp/.pl2.$$ /tmp/.pr1.$$ /tmp/.pr2.$$; echo "rc=$rc same=$same"')
        out = _run(NETNS, "sh", "-c", script)
        assert out.returncode == 0, out.stderr
        assert "rc=99 same=1" in out.stdout, (stage, out.stdout, out.stderr)
        assert "refusing" in out.stderr and "not a fresh network namespace" in out.stderr, out.stderr
        assert sorted(out.stderr.split("besides lo:")[1].split(")")[0].split()) == ["va", "vb"], out.stderr
    # a fresh network namespace but not pid 1 of a fresh pid namespace (whose
    # `kill -1` at the end would reach beyond the pair): refused too
    out = _run(NETNS, "sh", "-c", f"ARMCTL_PAIR_STAGE=a {PAIR} true -- true; echo rc=$?; ip -o link | wc -l")
    assert "rc=99" in out.stdout and "not the first process of a fresh pid namespace" in out.stderr
    assert out.stdout.split()[-1] == "1"


def test_pair_usage():
    for args in ([], ["true"], ["true", "--"], ["--", "true"], ["--link", "a", "sideways"]):
        p = _run(PAIR, *args)
        assert p.returncode == 2 and "usage" in p.stderr, args


def test_pair_works_unprivileged(nobody_copy):
    # without root (as nobody when this runs as root): unshare -r, the same pair
    # (a copy nobody can reach wherever the checkout is)
    pre = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"] if os.geteuid() == 0 else []
    pair = str(nobody_copy(PAIR)[0]) if os.geteuid() == 0 else PAIR
    out = subprocess.run(pre + [pair, "sleep", "10", "--", "sh", "-c",
                                'ip -o -4 addr show vpb; $ARMCTL_PAIR --exec a ip route'],
                         capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    assert "169.254.22.2/30" in out.stdout and "224.0.0.0/4 dev vpa" in out.stdout, out.stdout
