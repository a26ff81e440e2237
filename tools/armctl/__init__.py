"""armctl: Python access to the armctl C control core.

Names follow abr_control's package layout (armctl.arms, armctl.controllers,
armctl.path_planners, armctl.client, armctl.plot); the maths lives in the C
core once and is reached through thin ctypes bindings, all written one way
(armctl._ffi: a prototype table per module, struct sizes and constants read
from the C; armctl._lib finds the build).
"""
__version__ = "0.1.0"
