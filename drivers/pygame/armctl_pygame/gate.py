"""The pygame plant's COMMAND gate: drivers/mujoco/armsim_cmd.c itself (the
rules of lcmtypes/README.md "Sequence numbers" and "Lockstep": checked
decoding, msg_check's command rules, then order / duplicate / stale), through
$BUILD/libpygame_gate.so (drivers/pygame/c/pygame_gate.c), so armsim and this
plant accept COMMANDs by one implementation. The gate's memory is a block
allocated once here; offer() allocates nothing in C. With a key (Gate.key) the
C authenticates every COMMAND first (armsim_cmd_auth, msg_auth.h) and signs
the plant's STATEs (Gate.sign) with the same key, sender id and counter."""
import ctypes

from armctl import _ffi, _lib, msgs
from armctl._ffi import I, S, V

I64 = ctypes.c_int64
C = msgs.command_t
STATUS_FIELDS = ("command_seq", "command_state_seq", "command_age_us", "commands_applied", "commands_duplicate",
                 "rejected_size", "rejected_fingerprint", "rejected_joint_count", "rejected_nonfinite",
                 "rejected_range", "rejected_stale", "rejected_invalid", "rejected_order", "last_reject_reason",
                 "rejected_auth")
_so = None


def _load():
    global _so
    if _so is None:
        path = _lib.build_dir() / "libpygame_gate.so"
        if not path.exists():
            raise OSError(f"armctl-pygame: {path} not found; run `make` in {_lib.REPO}")
        _so = ctypes.CDLL(str(path))
    return _so


_C = _ffi.Binding({
    "pygame_gate_sizeof": ([], S),
    "pygame_gate_init": ([V, I, I64], None),
    "pygame_gate_key": ([V, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, S], I),
    "pygame_gate_sign": ([V, ctypes.c_char_p, ctypes.c_char_p, S], I),
    "armsim_cmd_offer": ([V, ctypes.c_char_p, S, I64, I64], I),
    "pygame_gate_newest": ([V, ctypes.POINTER(I), ctypes.POINTER(ctypes.c_double), ctypes.POINTER(I64),
                            ctypes.POINTER(I64)], I),
    "pygame_gate_status": ([V, I64, ctypes.POINTER(I64)], None),
}, loader=_load)


def _verdict(name):
    return ctypes.c_int.in_dll(_load(), "pygame_gate_" + name).value


class Newest:
    """The newest applied COMMAND's fields the plant uses."""
    __slots__ = ("mode", "tau", "seq")

    def __init__(self, mode, tau, seq):
        self.mode, self.tau, self.seq = mode, tau, seq


class Gate:
    def __init__(self, ndof, watchdog_us):
        L = _C.lib
        self.ACCEPTED, self.DUPLICATE, self.REJECTED = (_verdict(n) for n in ("accepted", "duplicate", "rejected"))
        self._g = ctypes.create_string_buffer(L.pygame_gate_sizeof() + 16)
        self._addr = (ctypes.addressof(self._g) + 15) & ~15   # aligned for the C struct
        L.pygame_gate_init(self._addr, ndof, watchdog_us)
        self.keyed = False
        self._mode, self._tau, self._seq, self._wall = I(), (ctypes.c_double * 16)(), I64(), I64()
        self._status = (I64 * 15)()
        self.newest = None          # the newest applied COMMAND (a Newest), None before the first
        self.newest_wall_us = 0

    def key(self, path, command_channel):
        """Authenticate COMMANDs received on command_channel and sign STATEs with the key
        file at path; raises ValueError with the C's message (the file and the fault)."""
        err = ctypes.create_string_buffer(512)
        if _C.lib.pygame_gate_key(self._addr, str(path).encode(), command_channel.encode(), err, len(err)):
            raise ValueError(err.value.decode(errors="replace") or f"--key {path}: cannot be used")
        self.keyed = True

    def sign(self, channel, data):
        """data (an encoded STATE for channel) with its auth tail filled in; data itself without a key."""
        if not self.keyed:
            return data
        buf = ctypes.create_string_buffer(bytes(data), len(data))
        if _C.lib.pygame_gate_sign(self._addr, channel.encode(), buf, len(data)):
            raise ValueError(f"cannot sign a {len(data)}-byte message for {channel}")
        return buf.raw

    def offer(self, data, now_us, awaited_state_seq=-1):
        """armsim_cmd_offer on one raw buffer received at wall time now_us; returns
        its verdict (self.ACCEPTED, .DUPLICATE, .REJECTED)."""
        L = _C.lib
        v = L.armsim_cmd_offer(self._addr, data, len(data), now_us, awaited_state_seq)
        if v == self.ACCEPTED:
            L.pygame_gate_newest(self._addr, ctypes.byref(self._mode), self._tau, ctypes.byref(self._seq),
                                 ctypes.byref(self._wall))
            self.newest = Newest(self._mode.value, list(self._tau), self._seq.value)
            self.newest_wall_us = self._wall.value
        return v

    def fill_status(self, m, now_us):
        """The gate's part of a driver_status_t m (armsim_cmd_status) at wall time now_us."""
        _C.lib.pygame_gate_status(self._addr, now_us, self._status)
        for k, v in zip(STATUS_FIELDS, self._status):
            setattr(m, k, v)
