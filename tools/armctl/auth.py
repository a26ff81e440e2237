"""armctl.auth: authenticated LCM messages (issue #21), the same rules as the
C module core/daemon/msg_auth.h, over libsodium through pysodium.

The protocol (lcmtypes/README.md "Authentication"): every authenticated type
ends with ``auth_sender`` (int64), ``auth_counter`` (int64) and ``mac``
(32 bytes), the last 48 bytes of its encoding. ::

    mac = crypto_auth(key, channel || b"\\0" || encoding with mac zeroed)

``auth_sender`` is a random non-zero id per Auth object (one per process),
``auth_counter`` max(previous + 1, CLOCK_REALTIME us); a receiver accepts a
valid MAC whose counter is within +-5 s of its clock and above the last one
accepted from that sender (a fixed table of WINDOW senders; a new sender
takes a free or aged-out entry, else is refused). Nothing mathematical is
done here: the MAC is libsodium's; this is framing.

Wrapping any lcm publish / subscribe (three lines)::

    auth = armctl.auth.Auth.from_file("/etc/armctl/key")   # or None: no key
    lc.publish(ch, armctl.auth.sign(auth, ch, msg.encode()))
    lc.subscribe(ch, armctl.auth.guard(auth, handler))    # drops and counts bad ones

``Auth.counts`` holds how many messages were accepted / rejected.
Make a key: ``python -m armctl.auth keygen FILE`` (32 random bytes, mode 600).
"""
import os
import stat
import struct
import sys
import threading
import time

import pysodium

KEYBYTES = pysodium.crypto_auth_KEYBYTES      # 32
MACBYTES = pysodium.crypto_auth_BYTES         # 32
TAIL = 16 + MACBYTES                          # auth_sender, auth_counter, mac
WINDOW_US = 5_000_000
SENDERS = 32                                  # as ARMCTL_AUTH_SENDERS

__all__ = ["Auth", "AuthError", "KeyFileError", "sign", "guard", "keygen", "now_us",
           "KEYBYTES", "TAIL", "WINDOW_US"]


class AuthError(ValueError):
    """A message failed verification (.why: 'short', 'mac', 'window', 'replay', 'full')."""

    def __init__(self, msg, why):
        super().__init__(msg)
        self.why = why


class KeyFileError(ValueError):
    """A key file cannot be used (unreadable, group/world accessible, wrong size)."""


def now_us():
    """CLOCK_REALTIME in microseconds (the clock counters and the window use)."""
    return time.clock_gettime_ns(time.CLOCK_REALTIME) // 1000


def _mac(key, channel, data):
    body = channel.encode() + b"\0" + bytes(data[:len(data) - MACBYTES]) + bytes(MACBYTES)
    return pysodium.crypto_auth(body, key)


class Auth:
    """One process's key, sender id and counter, and its table of senders seen.
    Thread-safe (one lock around the counter and the table)."""

    def __init__(self, key, sender=None):
        key = bytes(key)
        if len(key) != KEYBYTES:
            raise KeyFileError(f"key: need exactly {KEYBYTES} bytes, got {len(key)}")
        self.key = key
        while not sender:   # 0 means "no sender" on the wire
            sender = struct.unpack(">q", pysodium.randombytes(8))[0]
        self.sender = int(sender)
        self.counter = 0
        self._seen = {}                 # sender -> last accepted counter
        self._lock = threading.Lock()
        self.counts = {"accepted": 0, "rejected": 0}

    @classmethod
    def from_file(cls, path):
        """Read a key file: exactly 32 raw bytes, a regular file with no group/other
        permission bits. KeyFileError naming the file and the fault otherwise."""
        path = os.fspath(path)
        try:
            fd = os.open(path, os.O_RDONLY | os.O_NOCTTY)
        except OSError as e:
            raise KeyFileError(f"key file {path}: cannot open: {e.strerror}") from None
        try:
            st = os.fstat(fd)
            if not stat.S_ISREG(st.st_mode):
                raise KeyFileError(f"key file {path}: not a regular file")
            if st.st_mode & 0o077:
                raise KeyFileError(f"key file {path}: mode {stat.S_IMODE(st.st_mode):04o} gives "
                                   f"group/other access; refused (chmod 600 {path})")
            data = os.read(fd, KEYBYTES + 1)
        finally:
            os.close(fd)
        if len(data) != KEYBYTES:
            raise KeyFileError(f"key file {path}: {'more than ' if len(data) > KEYBYTES else ''}"
                               f"{min(len(data), KEYBYTES)} bytes, need exactly {KEYBYTES} raw bytes "
                               f"(python -m armctl.auth keygen {path})")
        return cls(data)

    def sign(self, channel, data, now=None):
        """data (an encoded authenticated type) with its tail filled in for channel (bytes)."""
        data = bytes(data)
        if len(data) < 8 + TAIL:
            raise ValueError(f"sign: {len(data)} bytes cannot be an authenticated message")
        with self._lock:
            t = now_us() if now is None else int(now)
            self.counter = t if t > self.counter else self.counter + 1
            head = data[:-TAIL] + struct.pack(">qq", self.sender, self.counter)
        return head + _mac(self.key, channel, head + bytes(MACBYTES))

    def verify(self, channel, data, now=None):
        """Check data received on channel; returns (sender, counter), or raises
        AuthError (and counts the rejection). The sender's last counter advances."""
        data = bytes(data)
        t = now_us() if now is None else int(now)
        try:
            if len(data) < 8 + TAIL:
                raise AuthError(f"{channel}: {len(data)} bytes, too short to be authenticated", "short")
            try:
                pysodium.crypto_auth_verify(data[-MACBYTES:], channel.encode() + b"\0" +
                                            data[:-MACBYTES] + bytes(MACBYTES), self.key)
            except ValueError:
                raise AuthError(f"{channel}: MAC does not verify (no key, another key, "
                                f"another channel, or altered)", "mac") from None
            sender, counter = struct.unpack(">qq", data[-TAIL:-MACBYTES])
            if sender == 0 or abs(counter - t) > WINDOW_US:
                raise AuthError(f"{channel}: auth_counter {counter} is {(counter - t) / 1e6:+.3f} s "
                                f"from this clock (window +-{WINDOW_US / 1e6:g} s)", "window")
            with self._lock:
                last = self._seen.get(sender)
                if last is not None and counter <= last:
                    raise AuthError(f"{channel}: auth_counter {counter} of sender {sender:#x} not "
                                    f"above its last {last} (a replay)", "replay")
                if last is None and len(self._seen) >= SENDERS:
                    old = [s for s, c in self._seen.items() if c < t - WINDOW_US]
                    if not old:
                        raise AuthError(f"{channel}: {SENDERS} senders active within the window; "
                                        f"new sender {sender:#x} refused", "full")
                    del self._seen[old[0]]
                self._seen[sender] = counter
                self.counts["accepted"] += 1
            return sender, counter
        except AuthError:
            with self._lock:
                self.counts["rejected"] += 1
            raise

    def accept(self, channel, data, now=None):
        """verify() as a boolean (rejections are counted in .counts)."""
        try:
            self.verify(channel, data, now)
            return True
        except AuthError:
            return False


def sign(auth, channel, data):
    """auth.sign(channel, data), or data unchanged when auth is None (no key)."""
    return bytes(data) if auth is None else auth.sign(channel, data)


def guard(auth, handler):
    """An lcm handler that calls handler(channel, data) only for messages auth
    accepts (all of them when auth is None)."""
    if auth is None:
        return handler

    def guarded(channel, data):
        if auth.accept(channel, data):
            handler(channel, data)
    return guarded


def keygen(path):
    """Write a new random key to path (mode 600, created; never overwrites)."""
    fd = os.open(os.fspath(path), os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    try:
        os.write(fd, pysodium.randombytes(KEYBYTES))
    finally:
        os.close(fd)


def _main(argv):
    if len(argv) != 2 or argv[0] != "keygen":
        print("usage: python -m armctl.auth keygen FILE", file=sys.stderr)
        return 2
    try:
        keygen(argv[1])
    except OSError as e:
        print(f"armctl.auth: {argv[1]}: {e.strerror}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
