"""tests/netns-run: a private network namespace with only lo, or a refusal.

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
