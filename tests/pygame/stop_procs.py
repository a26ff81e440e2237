"""How the pygame test scripts end the processes they started."""
import signal
import subprocess


def stop(procs, timeout=10.0):
    """SIGTERM each process in the order given and wait for it (SIGKILL after
    timeout s) before the next; returns their exit codes in that order."""
    rcs = []
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()
        rcs.append(p.returncode)
    return rcs
