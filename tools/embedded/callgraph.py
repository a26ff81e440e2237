"""Call graph, reachability and worst-case stack of the embedded check ELF.

Read from the linked image itself (arm-none-eabi-objdump -d, readelf -s and
the linker map), so it sees what really runs on the target: GCC's clones
(.constprop, .isra), inlining, tail calls, and the library code newlib's
libm brings in.

- Edges: `bl`, and `b`/`b.w`/conditional branches and `cbz`/`cbnz` whose
  target lies in another function (tail calls). `blx rN` and `bx rN` (rN
  not lr) are indirect calls; the core makes them only through the arm
  descriptor's function pointers, so their targets are the functions that
  the descriptor (NAME_model in the ELF) points at: those are added as
  roots explicitly, and an indirect call is bounded by the deepest of them.
- Frames: gcc -fstack-usage (.su files next to every object we compile);
  for code without one (newlib's libm, libc, libgcc) the sum of every stack
  pointer decrement in the function's disassembly (push/stmdb, vpush/vstmdb,
  sub sp, pre-decrement stores). That sum is never below the true frame and
  is checked against the .su figure of every function that has one (the
  larger is used). A decrement by a register (alloca, VLAs) is an error.
- Worst case of f = frame(f) + max over its calls (a tail call is counted
  as a call, which over-counts by the caller's frame: safe). Recursion is an
  error.

`python callgraph.py report ...` prints $(BUILD)/embedded/report.txt; the
tests import the module.
"""
import argparse
import functools
import pathlib
import re
import subprocess
import sys

# What a controller step may reach besides the core and the arm: libm, the
# three memory functions GCC emits calls to even when freestanding, libgcc's
# run-time ABI helpers, and newlib's __errno (libm's own wrappers set errno:
# it returns a pointer into newlib's static reentrancy struct; no I/O, no
# heap, no lock).
ALLOWED_LIBC = {"memcpy", "memset", "memmove", "__errno"}
# Roots of "a step": every controller's armctl_*_generate in the image and
# the path's next-row call (armctl_path_generate plans, and may call a user
# shape: it is not a step).
STEP_ROOT = re.compile(r"^armctl_\w+_generate$")
NOT_STEPS = {"armctl_path_generate"}

# a branch mnemonic: base, optional condition (inside an IT block, or B<c>), width
BRANCH = re.compile(r"^(blx|bx|bl|b|cbz|cbnz)(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)?(\.n|\.w)?$")


def _run(*cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def _reg_count(lst):
    """Registers in an objdump list such as 'r4, r5, lr' or 'd8-d11'."""
    n = 0
    for part in lst.split(","):
        part = part.strip()
        m = re.match(r"^([a-z]+)(\d+)-[a-z]+(\d+)$", part)
        n += int(m.group(3)) - int(m.group(2)) + 1 if m else 1
    return n


def _sp_decrement(mn, ops):
    """Bytes this instruction moves sp down by; None if it does not; -1 if by a register."""
    m = re.match(r"^\{(.*)\}$", ops)
    if mn in ("push", "push.w") and m:
        return 4 * _reg_count(m.group(1))
    if mn in ("stmdb", "stmdb.w", "stmfd") and ops.startswith("sp!,"):
        return 4 * _reg_count(ops.split("{", 1)[1].rstrip("}"))
    if mn in ("vpush", "vstmdb") and "{" in ops and (mn == "vpush" or ops.startswith("sp!,")):
        regs = ops.split("{", 1)[1].rstrip("}")
        return (8 if regs.strip().startswith("d") else 4) * _reg_count(regs)
    if mn in ("sub", "sub.w", "subw", "subs") and (ops.startswith("sp, ") or ops.startswith("sp,")):
        m = re.search(r"#(\d+)", ops)
        if m and (ops.startswith("sp, #") or ops.startswith("sp, sp, #")):
            return int(m.group(1))
        if re.match(r"^sp, (sp, )?r\d+", ops):
            return -1
    m = re.match(r"^\w+, (?:\w+, )?\[sp, #-(\d+)\]!$", ops)
    if mn in ("str", "str.w", "strd", "vstr", "vstr.64") and m:
        return int(m.group(1))
    return None


class Image:
    """One linked ELF: functions, their frames, direct and indirect calls."""

    def __init__(self, elf, prefix="arm-none-eabi-", su_dirs=()):
        self.elf = str(elf)
        self.prefix = prefix
        self._symbols()
        self._disassemble()
        self._map()
        self.su = {}
        for d in su_dirs:
            d = pathlib.Path(d)
            for su in sorted(d.glob("*.su")) + sorted(d.glob("core/*.su")) + sorted(d.glob("arms/*/*.su")):
                for line in su.read_text().splitlines():
                    loc, size, kind = line.split("\t")
                    name = loc.rsplit(":", 1)[1]
                    if kind.split(",")[0] != "static":
                        raise ValueError(f"{su}: {name} has a {kind} frame")
                    self.su.setdefault(name, []).append(int(size))

    def _symbols(self):
        self.funcs = {}      # name -> (start, size)
        self.objects = {}    # name -> (addr, size) data objects
        for line in _run(self.prefix + "readelf", "-sW", self.elf).splitlines():
            f = line.split()
            if len(f) < 8 or not f[0].endswith(":") or f[1] == "Value" or f[6] == "UND":
                continue
            value, size, typ, name = int(f[1], 16), int(f[2], 0), f[3], f[7]
            if typ == "FUNC":
                self.funcs.setdefault(name, (value & ~1, size))
            elif typ == "OBJECT":
                self.objects.setdefault(name, (value, size))
        self._starts = sorted((a, n) for n, (a, _s) in self.funcs.items())

    def func_at(self, addr):
        lo, hi = 0, len(self._starts)
        while lo < hi:
            mid = (lo + hi) // 2
            if self._starts[mid][0] <= addr:
                lo = mid + 1
            else:
                hi = mid
        if lo == 0:
            return None
        a, n = self._starts[lo - 1]
        return n if addr < a + max(self.funcs[n][1], 2) else None

    def _disassemble(self):
        self.calls = {n: set() for n in self.funcs}
        self.indirect = {n: 0 for n in self.funcs}
        self.disasm_frame = {n: 0 for n in self.funcs}
        self.dynamic = set()
        self.insns = {n: [] for n in self.funcs}
        cur = None
        for line in _run(self.prefix + "objdump", "-d", "--no-show-raw-insn", self.elf).splitlines():
            m = re.match(r"^([0-9a-f]+) <(.+)>:$", line)
            if m:
                cur = m.group(2) if m.group(2) in self.funcs else None
                continue
            m = re.match(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*?)\s*(?:@.*)?$", line)
            if not m or cur is None:
                continue
            addr, mn, ops = int(m.group(1), 16), m.group(2), m.group(3)
            if mn.startswith("."):      # data (.word) in a literal pool
                continue
            self.insns[cur].append((addr, mn, ops))
            d = _sp_decrement(mn, ops)
            if d == -1:
                self.dynamic.add(cur)
            elif d:
                self.disasm_frame[cur] += d
            t = re.match(r"^(?:r\d+, )?([0-9a-f]+) <", ops)
            br = BRANCH.match(mn)
            base = br.group(1) if br else None
            if base in ("bl", "blx") and t:
                callee = self.func_at(int(t.group(1), 16))
                if callee:
                    self.calls[cur].add(callee)
            elif base == "blx" or (base == "bx" and ops != "lr"):
                self.indirect[cur] += 1                # through a register
            elif base in ("b", "cbz", "cbnz") and t:
                callee = self.func_at(int(t.group(1), 16))
                if callee and callee != cur:
                    self.calls[cur].add(callee)    # tail call
            elif (mn.startswith(("ldr", "mov")) and ops.startswith("pc,")
                  and "[sp]" not in ops and ops != "pc, lr"):
                self.indirect[cur] += 1                # a computed jump (not a return)

    def _map(self):
        """origin[name] = the input file (object or archive member) of each function."""
        self.origin = {}
        mp = pathlib.Path(self.elf).with_suffix(".map")
        text = mp.read_text()
        text = text[text.index("Linker script and memory map"):]
        ranges = []
        pending = None
        for line in text.splitlines():
            m = re.match(r"^ (\.\S+)\s*$", line)
            if m:
                pending = m.group(1)
                continue
            m = re.match(r"^ (\.\S+)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$", line)
            if m and (m.group(1) or pending):
                sec = m.group(1) or pending
                ranges.append((int(m.group(2), 16), int(m.group(3), 16), sec, m.group(4).strip()))
            pending = None
        self.sections = ranges
        for name, (start, _size) in self.funcs.items():
            for a, s, _sec, f in ranges:
                if a <= start < a + s:
                    self.origin[name] = f
                    break

    # ---- frames and the worst case ---------------------------------------

    def frame(self, name):
        base = re.sub(r"(\.(constprop|isra|part|cold)(\.\d+)?)+$", "", name)
        su = self.su.get(name) or self.su.get(re.sub(r"\.\d+$", "", name)) or self.su.get(base)
        d = self.disasm_frame[name]
        return max([d] + (su or []))

    def su_mismatches(self):
        """Functions whose disassembly sum is below their -fstack-usage frame (should be none)."""
        bad = []
        for n in self.funcs:
            su = self.su.get(n) or self.su.get(re.sub(r"\.\d+$", "", n))
            if su and len(su) == 1 and self.disasm_frame[n] < su[0]:
                bad.append((n, self.disasm_frame[n], su[0]))
        return bad

    def descriptor_targets(self, model_symbol):
        """Functions whose (Thumb) address is stored in the descriptor object."""
        addr, size = self.objects[model_symbol]
        words = self._read_words(addr, size)
        out = set()
        for w in words:
            if w & 1:
                f = self.func_at(w & ~1)
                if f and self.funcs[f][0] == (w & ~1):
                    out.add(f)
        return out

    def _read_words(self, addr, size):
        """Little-endian 32-bit words at [addr, addr + size) of the loaded image."""
        hexdump = _run(self.prefix + "objdump", "-s", "--start-address=" + hex(addr),
                       "--stop-address=" + hex(addr + size), self.elf)
        data = bytearray()
        for line in hexdump.splitlines():
            m = re.match(r"^ ([0-9a-f]+) ((?:[0-9a-f]{2,8} ){1,4})", line + " ")
            if m:
                data += bytes.fromhex("".join(m.group(2).split()))
        return [int.from_bytes(data[i:i + 4], "little") for i in range(0, len(data) - 3, 4)]

    def reachable(self, roots):
        seen, todo = set(), list(roots)
        while todo:
            f = todo.pop()
            if f in seen:
                continue
            seen.add(f)
            todo.extend(self.calls[f])
        return seen

    def worst(self, root, indirect_bound=None):
        """(bytes, chain) of the deepest call chain from root; indirect calls cost indirect_bound."""
        @functools.lru_cache(maxsize=None)
        def go(f, depth=0):
            if depth > 200:
                raise ValueError(f"recursion through {f}")
            if f in self.dynamic:
                raise ValueError(f"{f} moves sp by a register (alloca/VLA): no static bound")
            best, chain = 0, ()
            for c in sorted(self.calls[f]):
                b, ch = go(c, depth + 1)
                if b > best:
                    best, chain = b, ch
            if self.indirect[f]:
                if indirect_bound is None:
                    raise ValueError(f"{f} makes an indirect call and no bound was given")
                b, ch = indirect_bound
                if b > best:
                    best, chain = b, ("(descriptor call)",) + ch
            return self.frame(f) + best, (f,) + chain
        return go(root)

    def worst_through(self, root, via, indirect_bound):
        """(bytes, chain) of the deepest chain from root that passes through via."""
        @functools.lru_cache(maxsize=None)
        def go(f):
            if f == via:
                return self.worst(via, indirect_bound)
            best = None
            for c in sorted(self.calls[f]):
                r = go(c)
                if r and (best is None or r[0] > best[0]):
                    best = r
            return (self.frame(f) + best[0], (f,) + best[1]) if best else None
        return go(root)

    def arm_bound(self, arm):
        """Deepest of the arm's descriptor functions: (bytes, chain)."""
        targets = self.descriptor_targets(arm + "_model")
        worst = max((self.worst(t) for t in targets), key=lambda x: x[0])
        return worst, targets

    def kind(self, name):
        """Where a function comes from: core, controllers, arm, program, libm, libc, libgcc."""
        return part_of(self.origin.get(name, ""))

    def disallowed(self, reach):
        """Reachable functions outside core, controllers, arm, libm and the allowed libc/libgcc ones."""
        bad = []
        for f in sorted(reach):
            k = self.kind(f)
            if k in ("core", "controllers", "arm", "libm"):
                continue
            if k == "libc" and f in ALLOWED_LIBC:
                continue
            if k == "libgcc" and f.startswith("__aeabi_"):
                continue
            if k == "libgcc" and all(self.kind(g) == "libgcc" for g in self.callers(f, reach)):
                continue   # libgcc's own helpers below an __aeabi_ entry point
            bad.append((f, k, self.origin.get(f, "?")))
        return bad

    def callers(self, f, within):
        return [g for g in within if f in self.calls[g]]


# The core proper; every other object of core/src is a controller (osc,
# nullspace, joint_ctrl, floating, and whatever controllers come next).
CORE_OBJS = {"la.o", "rot.o", "path.o", "path_profiles.o", "status.o", "consts.o"}


def part_of(f):
    """The part an input file of the link belongs to (a map file's object or archive member)."""
    member = re.search(r"\(([^()]+)\)$", f)
    if "libm.a(" in f:
        return "libm"
    if "libc.a(" in f:
        return "libc"
    if "libgcc.a(" in f:
        return "libgcc"
    if "libarmctl.a(" in f or "/core/" in f:
        obj = member.group(1) if member else pathlib.Path(f).name
        return "core" if obj in CORE_OBJS else "controllers"
    if "/arms/" in f:
        return "arm"
    return "program"


def step_reach(img, arm):
    """Everything reachable from a controller step or a path row, the arm's functions included."""
    targets = img.descriptor_targets(arm + "_model")
    return img.reachable(step_roots(img) + sorted(targets)), targets


def step_roots(img):
    roots = sorted(f for f in img.funcs if STEP_ROOT.match(f) and f not in NOT_STEPS)
    return roots + ["armctl_path_next"]


def sizes_linked(img):
    """{part: {text, data, bss}} of the input sections linked into the ELF."""
    parts = {}
    for _a, s, sec, f in img.sections:
        if f.startswith("load address") or s == 0:
            continue
        part = part_of(f)
        if part in ("libc", "libgcc"):
            part = "libc+libgcc"
        kind = "text" if sec.startswith((".text", ".rodata")) else "data" if sec.startswith(".data") \
            else "bss" if sec.startswith((".bss", "COMMON")) else None
        if kind is None:
            continue
        parts.setdefault(part, {"text": 0, "data": 0, "bss": 0})[kind] += s
    return parts


def sizes_objects(prefix, build, arm):
    """{part: {text, data, bss}} of the compiled objects, everything in them (before --gc-sections)."""
    objs = {"core": [], "controllers": [], "arm": [pathlib.Path(build) / "arms" / arm / (arm + ".o")]}
    for o in sorted((pathlib.Path(build) / "core").glob("*.o")):
        objs["core" if o.name in CORE_OBJS else "controllers"].append(o)
    out = {}
    for part, files in objs.items():
        tot = {"text": 0, "data": 0, "bss": 0}
        for line in _run(prefix + "size", *map(str, files)).splitlines()[1:]:
            t, d, b = (int(x) for x in line.split()[:3])
            tot["text"] += t
            tot["data"] += d
            tot["bss"] += b
        out[part] = tot
    return out


def parse_output(text):
    """The check's output: {'arrays': {name: [float]}, 'stack': {name: [bytes]}, 'end': bool, 'head': str}."""
    import struct
    arrays, stack, end, head = {}, {}, False, ""
    for line in text.splitlines():
        f = line.split()
        if not f:
            continue
        if f[0] == "H":
            head = line
        elif f[0] == "A":
            vals = [struct.unpack("<d", bytes.fromhex(h)[::-1])[0] for h in f[3:]]
            assert len(vals) == int(f[2]), line[:80]
            name = f[1]
            k = 1
            while name in arrays:       # repeated names (status codes) are numbered
                k += 1
                name = f"{f[1]}#{k}"
            arrays[name] = vals
        elif f[0] == "S":
            stack.setdefault(f[1], []).append(int(f[2]))
        elif f[0] == "E" and len(f) >= 2 and f[1] == "armctl-embedded-check":
            end = len(f) == 3     # "E armctl-embedded-check N"; a trailing FAILED is not an end
    return {"arrays": arrays, "stack": stack, "end": end, "head": head}


def _chain(img, chain):
    return " > ".join(f"{c} ({img.frame(c)})" if c in img.funcs else c for c in chain)


def report(args):
    lines = []
    out = lines.append
    imgs = {}
    for label, d in (("NMAX=16", args.build), (f"NMAX={args.nmax_small}", args.small)):
        img = Image(pathlib.Path(d) / f"check_{args.arm}.elf", args.prefix, [d])
        imgs[label] = (img, d)
    cc = _run(args.prefix + "gcc", "--version").splitlines()[0]
    out(f"armctl embedded report: ARM={args.arm} on Cortex-M7 (fpv5-d16, hard float), {cc}")
    out("Flags: -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -O2 -std=c99 -ffreestanding "
        "-fbuiltin -fno-math-errno -ffp-contract=off; asserts = __builtin_trap() (tools/embedded/include/assert.h)")
    out("")
    out("Worst-case stack (bytes) from the linked ELF's call graph (tools/embedded/callgraph.py):")
    out("frames from gcc -fstack-usage, libm/libc from their disassembly; calls through the")
    out("descriptor bounded by the deepest of the arm's functions (with their callees).")
    out("Over-approximations, all on the safe side: every branch counts (e.g. armctl_null_generate's")
    out("own M(q) call, which an OSC never makes: it passes its M), a tail call counts as a call,")
    out("and libm frames are the sum of all their stack-pointer decrements.")
    out("")
    target = 8192
    summary = {}
    for label, (img, d) in imgs.items():
        (ab, achain), targets = img.arm_bound(args.arm)
        out(f"[{label}] descriptor bound: {ab} ({' > '.join(achain)}); "
            f"{len(targets)} descriptor functions: {', '.join(sorted(targets))}")
        for title, root in (("OSC step, armctl_osc_generate (any DOF, Damping, pinv branch included)",
                             "armctl_osc_generate"),
                            ("path next row, armctl_path_next", "armctl_path_next"),
                            ("Joint step, armctl_joint_generate", "armctl_joint_generate"),
                            ("Floating step, armctl_floating_generate", "armctl_floating_generate")):
            b, chain = img.worst(root, (ab, achain))
            summary[(label, root)] = b
            out(f"[{label}] {title}: {b}")
            out(f"           deepest chain: {_chain(img, chain)}")
            if root == "armctl_osc_generate":
                b, chain = img.worst_through(root, "armctl_la_pinv", (ab, achain))
                summary[(label, "pinv")] = b
                out(f"           through the singular (pinv) branch: {b}: {_chain(img, chain)}")
        out("")
    osc16 = summary[("NMAX=16", "armctl_osc_generate")]
    oscs = summary[(f"NMAX={args.nmax_small}", "armctl_osc_generate")]
    out(f"Target: OSC step <= {target} bytes: {osc16} at NMAX=16 ({'met' if osc16 <= target else 'NOT MET'}), "
        f"{oscs} at NMAX={args.nmax_small}")
    out("")
    out("Measured under qemu-system-arm -M mps2-an500 (stack painted before each call; the whole")
    out("call: the check's wrapper, the step and everything below it) vs the static bound of that wrapper:")
    for label, (img, d) in imgs.items():
        run = parse_output((pathlib.Path(d) / f"qemu_{args.arm}.txt").read_text())
        (ab, achain), _t = img.arm_bound(args.arm)
        wrap = {"joint": "joint_step", "path_next": "path_next"}
        for name, vals in run["stack"].items():
            w = wrap.get(name, "osc_step")
            out(f"[{label}] {name:16s} measured {max(vals):5d}   bound({w}) {img.worst(w, (ab, achain))[0]:5d}")
    out("")
    img = imgs["NMAX=16"][0]
    reach, targets = step_reach(img, args.arm)
    bad = img.disallowed(reach)
    by = {}
    for f in reach:
        by.setdefault(img.kind(f), []).append(f)
    out("Reachable from a controller step or a path row (roots: " + ", ".join(step_roots(img)) +
        " and the descriptor's functions):")
    for k in ("core", "controllers", "arm", "libm", "libc", "libgcc", "program"):
        if k in by:
            names = sorted(by[k])
            shown = ", ".join(names) if k in ("libm", "libc", "libgcc", "program") else f"{len(names)} functions"
            out(f"  {k:12s} {shown}")
    out("  disallowed: " + (", ".join(f"{f} ({k})" for f, k, _o in bad) if bad else "none"))
    calls_sqrt = [f for f in reach if "sqrt" in img.calls[f]]
    nv = sum(1 for f in reach for _a, mn, _o in img.insns[f] if mn.startswith("vsqrt.f64"))
    out(f"sqrt: {nv} vsqrt.f64 instructions in reachable code; calls to a sqrt function: "
        f"{', '.join(calls_sqrt) if calls_sqrt else 'none'}")
    out("")
    out("Sizes (bytes; text = code + read-only data):")
    objs = sizes_objects(args.prefix, args.build, args.arm)
    linked = sizes_linked(img)
    out(f"  {'part':12s} {'objects: text':>14s} {'data':>6s} {'bss':>6s}   {'linked: text':>13s} {'data':>6s} {'bss':>6s}")
    for part in ("core", "controllers", "arm", "libm", "libc+libgcc", "program"):
        o = objs.get(part)
        l_ = linked.get(part, {"text": 0, "data": 0, "bss": 0})
        ot = f"{o['text']:14d} {o['data']:6d} {o['bss']:6d}" if o else f"{'-':>14s} {'-':>6s} {'-':>6s}"
        out(f"  {part:12s} {ot}   {l_['text']:13d} {l_['data']:6d} {l_['bss']:6d}")
    out("  (objects: everything compiled, before --gc-sections; linked: what check_"
        f"{args.arm}.elf keeps; core = la, rot, path, status, consts; controllers = osc, nullspace, "
        "joint_ctrl, floating and any other controller; program = the check, start-up and its buffers)")
    print("\n".join(lines))
    return 0 if osc16 <= target and not bad else 1


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("report")
    r.add_argument("--prefix", default="arm-none-eabi-")
    r.add_argument("--arm", required=True)
    r.add_argument("--build", required=True)
    r.add_argument("--small", required=True)
    r.add_argument("--nmax-small", required=True)
    args = ap.parse_args(argv)
    return report(args)


if __name__ == "__main__":
    sys.exit(main())
