"""What the controller tests share: the arms they run on, random joint
positions inside the limits, and a function's parameters as (name, default)."""
import inspect

import numpy as np

ARMS = ["threejoint", "ur5", "jaco2"]


def rand_q(rng, arm):
    """A uniform q inside the arm's joint limits (an unlimited joint in [-pi, pi))."""
    lo = np.where(arm.joint_limited, arm.q_min, -np.pi)
    hi = np.where(arm.joint_limited, arm.q_max, np.pi)
    return lo + (hi - lo) * rng.random(arm.ndof)


def params(f):
    """f's parameters after self, as [(name, default)] (inspect.Parameter.empty: none)."""
    return [(p.name, p.default) for p in inspect.signature(f).parameters.values()][1:]
