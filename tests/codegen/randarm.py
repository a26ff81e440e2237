"""Random serial MJCF arms for checking generated dynamics against MuJoCo 2.2.

`make_arm(seed)` returns (xml_text, features): a deterministic (seeded) arm
of 2..8 joints that exercises every MJCF construct codegen claims to support:

- body orientations in every form (`quat`, `axisangle`, `euler`, `xyaxes`,
  `zaxis`, none), with the compiler's `angle` in radian, degree, or left at
  MuJoCo's default (degree), and several `eulerseq` (intrinsic, extrinsic,
  mixed, proper Euler);
- inertial frames with `pos` and every orientation form, `diaginertia` and
  `fullinertia` (positive definite, triangle inequality holds because the
  principal moments come from a positive second-moment distribution);
- joints with random (unnormalised) axes, anchors `pos`, `ref`, some slide
  joints, set directly or through `<default>` classes (one nested in
  another) and `childclass`;
- welded bodies inside the chain, a chain body with two joints (every other
  arm), a side branch with its own hinge and a grandchild (with a ball
  joint in some arms) that codegen must lump at its reference pose, a rigid
  side body without joints;
- sites on intermediate bodies in every orientation form, and the `EE` site
  with an offset and orientation;
- optionally a non-default gravity vector.

The trade-off: MuJoCo is the only judge of what the file means, so this
module never computes kinematics itself; it only records which features it
used (`features`) so the tests can assert that every form is covered.
"""
import math
import random

ORIENT_FORMS = ("quat", "axisangle", "euler", "xyaxes", "zaxis", "none")
EULERSEQS = ("xyz", "XYZ", "zyx", "ZYX", "zxz", "xYz", "ZyX", "yzy")


def _fmt(v):
    return " ".join("%.17g" % x for x in v)


def _unit(rng):
    while True:
        v = [rng.gauss(0, 1) for _ in range(3)]
        n = math.sqrt(sum(x * x for x in v))
        if n > 1e-3:
            return [x / n for x in v]


def _vec(rng, scale):
    return [rng.uniform(-scale, scale) for _ in range(3)]


class _Arm:
    def __init__(self, seed, ndof=None, serial=False):
        self.serial = serial
        self.rng = random.Random(1000003 * seed + 17)
        self.seed = seed
        rng = self.rng
        # compiler angle: radian, degree (explicit) or degree by MuJoCo's default.
        self.angle_mode = ("radian", "degree", "default")[seed % 3]
        self.degree = self.angle_mode != "radian"
        self.eulerseq = EULERSEQS[seed % len(EULERSEQS)]
        self.features = {"angle:" + self.angle_mode, "eulerseq:" + self.eulerseq}
        self.form_counter = seed * 5
        self.inertia_counter = seed * 3
        self.ndof = 2 + seed % 7 if ndof is None else ndof
        # default-class joint axes, drawn per arm
        self.class_axis = {c: _vec(rng, 1.0) for c in ("hA", "hB", "sA")}

    # -- orientation attribute in a given form ---------------------------
    def _ang(self, rad):
        self.features.add("angle_used:" + ("degree" if self.degree else "radian"))
        return math.degrees(rad) if self.degree else rad

    def orient_attr(self, form):
        rng = self.rng
        self.features.add("orient:" + form)
        if form == "none":
            return ""
        if form == "quat":
            q = [rng.gauss(0, 1) for _ in range(4)]
            s = rng.uniform(0.5, 2.0)  # unnormalised on purpose
            return ' quat="%s"' % _fmt([s * x for x in q])
        if form == "axisangle":
            a = _vec(rng, 1.0)
            return ' axisangle="%s"' % _fmt(a + [self._ang(rng.uniform(-math.pi, math.pi))])
        if form == "euler":
            self.features.add("euler_with_eulerseq:" + self.eulerseq)  # eulerseq matters only here
            return ' euler="%s"' % _fmt([self._ang(rng.uniform(-math.pi, math.pi)) for _ in range(3)])
        if form == "xyaxes":
            x = _vec(rng, 1.0)
            y = _vec(rng, 1.0)  # not orthogonal to x: MuJoCo orthogonalises
            # keep y well away from parallel to x
            if abs(sum(a * b for a, b in zip(x, y))) > 0.9 * math.sqrt(sum(a * a for a in x) * sum(b * b for b in y)):
                y = [x[1], -x[0] + 0.3, x[2] + 0.7]
            return ' xyaxes="%s"' % _fmt(x + y)
        if form == "zaxis":
            return ' zaxis="%s"' % _fmt(_vec(rng, 1.0))
        raise ValueError(form)

    def next_form(self):
        f = ORIENT_FORMS[self.form_counter % len(ORIENT_FORMS)]
        self.form_counter += 1
        return f

    # -- inertial ---------------------------------------------------------
    def inertial(self, indent):
        rng = self.rng
        mass = rng.uniform(0.2, 5.0)
        # principal moments from second moments s_i > 0: I_x = s_y + s_z, ...
        # which satisfies the triangle inequality and positive definiteness.
        s = [mass * rng.uniform(0.001, 0.05) for _ in range(3)]
        d = [s[1] + s[2], s[0] + s[2], s[0] + s[1]]
        pos = _vec(rng, 0.15)
        k = self.inertia_counter
        self.inertia_counter += 1
        if k % 3 == 2:
            # fullinertia = R diag(d) R^T for a random rotation R
            R = _rand_rot(rng)
            I = [[sum(R[i][k2] * d[k2] * R[j][k2] for k2 in range(3)) for j in range(3)] for i in range(3)]
            self.features.add("inertia:full")
            return '%s<inertial pos="%s" mass="%.17g" fullinertia="%s"/>\n' % (
                indent, _fmt(pos), mass, _fmt([I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]]))
        self.features.add("inertia:diag")
        form = ORIENT_FORMS[(k + self.seed) % len(ORIENT_FORMS)]
        o = self.orient_attr(form)
        self.features.add("inertial_orient:" + form)
        return '%s<inertial pos="%s" mass="%.17g" diaginertia="%s"%s/>\n' % (indent, _fmt(pos), mass, _fmt(d), o)

    # -- joints -----------------------------------------------------------
    def joint(self, name, indent, slide, in_childclass):
        """A joint element; how its type/axis are expressed varies."""
        rng = self.rng
        pos = _vec(rng, 0.1)
        ref = rng.uniform(-0.2, 0.2) if slide else self._ang(rng.uniform(-1.0, 1.0))
        how = rng.randrange(3)
        attrs = ' name="%s" pos="%s"' % (name, _fmt(pos))
        if rng.random() < 0.7:
            attrs += ' ref="%.17g"' % ref
            self.features.add("joint:ref")
        if rng.random() < 0.3:
            lo = rng.uniform(-2.5, -0.5)
            hi = rng.uniform(0.5, 2.5)
            if slide:
                lo, hi = 0.2 * lo, 0.2 * hi
            else:
                lo, hi = self._ang(lo), self._ang(hi)
            attrs += ' limited="true" range="%.17g %.17g"' % (lo, hi)
            self.features.add("joint:range")
        if how == 0 or in_childclass and slide:
            attrs += ' type="%s" axis="%s"' % ("slide" if slide else "hinge", _fmt(_vec(rng, 1.0)))
            self.features.add("joint:explicit")
        elif slide:
            attrs += ' class="sA"'
            self.features.add("joint:class_slide")
        elif how == 1 and not in_childclass:
            attrs += ' class="hA"'
            self.features.add("joint:class")
        elif how == 1:
            # nested class hBr (inside hB): axis and type from hB, ref from hBr (unless set above)
            attrs += ' class="hBr"'
            self.features.add("joint:nested_class")
        elif in_childclass:
            # type and axis inherited from the body's childclass (hB)
            self.features.add("joint:childclass")
        else:
            attrs += ' axis="%s"' % _fmt(_vec(rng, 1.0))  # type from top-level default (hinge)
            self.features.add("joint:default_type")
        self.features.add("joint:slide" if slide else "joint:hinge")
        return "%s<joint%s/>\n" % (indent, attrs)

    def geom(self, indent):
        rng = self.rng
        kind = rng.randrange(3)
        a, b = _vec(rng, 0.2), _vec(rng, 0.2)
        if kind == 0:
            return '%s<geom type="capsule" fromto="%s" size="0.03"/>\n' % (indent, _fmt(a + b))
        if kind == 1:
            return '%s<geom type="box" pos="%s" size="0.04 0.03 0.02"%s/>\n' % (indent, _fmt(a), self.orient_attr("quat"))
        return '%s<geom type="cylinder" fromto="%s" size="0.025"/>\n' % (indent, _fmt(a + b))

    def site(self, name, indent, form):
        self.features.add("site_orient:" + form)
        return '%s<site name="%s" pos="%s"%s/>\n' % (indent, name, _fmt(_vec(self.rng, 0.1)), self.orient_attr(form))

    # -- whole model ------------------------------------------------------
    def build(self):
        rng = self.rng
        n = self.ndof
        slide = [rng.random() < 0.25 for _ in range(n)]
        slide[self.seed % n] = self.seed % 2 == 1  # roughly half the arms surely have one
        welded_after = rng.randrange(n)           # a joint-less chain body after this joint
        branch_at = rng.randrange(max(1, n - 1))  # side branch hangs off this chain body
        childclass_at = rng.randrange(n)          # chain body carrying childclass="hB"
        # every other arm: one chain body carries two joints (j_k and j_k+1), as MuJoCo allows
        double_at = rng.randrange(n - 1) if (self.seed % 2 == 0 and n >= 3) else -1
        if self.serial:   # a plain serial chain of hinges: what bench-scaling compares with MuJoCo
            slide = [False] * n
            welded_after = branch_at = double_at = -1
        if double_at >= 0:
            childclass_at = double_at if childclass_at == double_at + 1 else childclass_at
            branch_at = double_at if branch_at == double_at + 1 else branch_at
            welded_after = double_at if welded_after == double_at + 1 else welded_after

        out = []
        out.append('<mujoco model="randarm%d">\n' % self.seed)
        if self.angle_mode == "default":
            out.append('  <compiler eulerseq="%s"/>\n' % self.eulerseq)
        else:
            out.append('  <compiler angle="%s" eulerseq="%s"/>\n' % (self.angle_mode, self.eulerseq))
        if self.seed % 2 == 0:
            g = _vec(rng, 10.0)
            out.append('  <option gravity="%s"/>\n' % _fmt(g))
            self.features.add("gravity:custom")
        out.append("  <default>\n")
        out.append('    <geom contype="0" conaffinity="0" rgba="0.6 0.6 0.7 1"/>\n')
        out.append('    <joint type="hinge"/>\n')
        out.append('    <site size="0.01"/>\n')
        out.append('    <default class="hA"><joint axis="%s"/></default>\n' % _fmt(self.class_axis["hA"]))
        out.append('    <default class="sA"><joint type="slide" axis="%s"/></default>\n' % _fmt(self.class_axis["sA"]))
        out.append('    <default class="hB">\n')
        out.append('      <joint type="hinge" axis="%s"/>\n' % _fmt(self.class_axis["hB"]))
        out.append('      <geom rgba="0.8 0.4 0.2 1"/>\n')
        out.append('      <default class="hBr"><joint ref="%.17g"/></default>\n' % self._ang(0.3 + 0.05 * self.seed))
        out.append("    </default>\n")
        out.append("  </default>\n")
        out.append("  <worldbody>\n")
        out.append('    <geom type="plane" size="2 2 0.1"/>\n')

        depth = 2
        closers = []
        # fixed base body: pose only, no joint
        ind = "  " * depth
        out.append('%s<body name="base" pos="%s"%s>\n' % (ind, _fmt(_vec(rng, 0.3)), self.orient_attr(self.next_form())))
        out.append(self.inertial(ind + "  "))
        out.append(self.geom(ind + "  "))
        closers.append(ind + "</body>\n")
        depth += 1
        in_cc = False
        for i in range(n):
            if double_at >= 0 and i == double_at + 1:
                continue  # its joint is the second one of body link<i-1>
            ind = "  " * depth
            cc = ""
            if i == childclass_at:
                cc = ' childclass="hB"'
                in_cc = True
                self.features.add("childclass")
            out.append('%s<body name="link%d" pos="%s"%s%s>\n' % (
                ind, i, _fmt(_vec(rng, 0.4)), self.orient_attr(self.next_form()), cc))
            out.append(self.inertial(ind + "  "))
            out.append(self.joint("j%d" % i, ind + "  ", slide[i], in_cc))
            if i == double_at:
                out.append(self.joint("j%d" % (i + 1), ind + "  ", slide[i + 1], in_cc))
                self.features.add("multi_joint_body")
            out.append(self.geom(ind + "  "))
            out.append(self.site("site%d" % i, ind + "  ", self.next_form()))
            if i == branch_at:
                bi = ind + "  "
                # side branch with its own hinge, lumped by codegen at ref
                out.append('%s<body name="side%d" pos="%s"%s>\n' % (bi, i, _fmt(_vec(rng, 0.2)), self.orient_attr(self.next_form())))
                out.append(self.inertial(bi + "  "))
                out.append('%s  <joint name="sidej%d" type="hinge" axis="%s" pos="%s" ref="%.17g"/>\n' % (
                    bi, i, _fmt(_vec(rng, 1.0)), _fmt(_vec(rng, 0.05)), self._ang(rng.uniform(-0.8, 0.8))))
                out.append(self.geom(bi + "  "))
                out.append('%s  <body name="side%d_tip" pos="%s"%s>\n' % (bi, i, _fmt(_vec(rng, 0.1)), self.orient_attr(self.next_form())))
                out.append(self.inertial(bi + "    "))
                if self.seed % 3 == 1:
                    # a ball joint off the chain is lumped like any other side joint (qpos0 = identity)
                    out.append('%s    <joint name="sideball%d" type="ball" pos="%s"/>\n' % (bi, i, _fmt(_vec(rng, 0.05))))
                    self.features.add("side_ball_joint")
                out.append("%s  </body>\n" % bi)
                out.append("%s</body>\n" % bi)
                # rigid side body, no joint
                out.append('%s<body name="rigid%d" pos="%s"%s>\n' % (bi, i, _fmt(_vec(rng, 0.2)), self.orient_attr(self.next_form())))
                out.append(self.inertial(bi + "  "))
                out.append("%s</body>\n" % bi)
                self.features.add("side_branch")
            closers.append(ind + "</body>\n")
            depth += 1
            if i == welded_after and i < n - 1:
                ind = "  " * depth
                out.append('%s<body name="weld%d" pos="%s"%s>\n' % (ind, i, _fmt(_vec(rng, 0.3)), self.orient_attr(self.next_form())))
                out.append(self.inertial(ind + "  "))
                closers.append(ind + "</body>\n")
                depth += 1
                self.features.add("welded_body")
        ind = "  " * depth
        out.append(self.site("EE", ind, self.next_form()))
        for c in reversed(closers):
            out.append(c)
        out.append("  </worldbody>\n")
        out.append("  <actuator>\n")
        for i in range(n):
            # torque limits in every form codegen reads: ctrlrange x |gear| (x |gain| for general),
            # forcerange, both (the smaller wins), and a servo bounded by its forcerange only
            k = (i + self.seed) % 5
            out.append(('    <motor joint="j%d" ctrlrange="-10 10" ctrllimited="true"/>\n',
                        '    <motor joint="j%d" ctrlrange="-3 4" ctrllimited="true" gear="-2.5"/>\n',
                        '    <general joint="j%d" ctrlrange="-2 2" ctrllimited="true" gainprm="3.5" gear="1.5"/>\n',
                        '    <motor joint="j%d" ctrlrange="-10 10" ctrllimited="true" forcerange="-7 7" forcelimited="true"/>\n',
                        '    <position joint="j%d" kp="20" ctrlrange="-1 1" ctrllimited="true" forcerange="-12 12" forcelimited="true"/>\n')[k] % i)
            self.features.add("actuator:%d" % k)
        out.append("  </actuator>\n")
        out.append("</mujoco>\n")
        return "".join(out)


def _rand_rot(rng):
    q = [rng.gauss(0, 1) for _ in range(4)]
    nq = math.sqrt(sum(x * x for x in q))
    w, x, y, z = (c / nq for c in q)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def make_arm(seed, ndof=None, serial=False):
    """(xml_text, features) for random arm `seed` (int >= 0); ndof = 2 + seed % 7 unless
    given (>= 2; the scaling bench and tests use up to 16). serial: hinges only, no side
    branch, welded body or two-joint body (every body of the MuJoCo model is on the chain)."""
    arm = _Arm(seed, ndof, serial)
    xml = arm.build()
    return xml, frozenset(arm.features)


def write_arm(seed, directory, ndof=None, name=None, serial=False):
    """Write random arm `seed` to directory/randarm<seed>.xml (or name.xml); returns (path, features)."""
    import pathlib
    xml, feats = make_arm(seed, ndof, serial)
    path = pathlib.Path(directory) / ("%s.xml" % (name or "randarm%d" % seed))
    path.write_text(xml)
    return path, feats


if __name__ == "__main__":
    import sys
    print(make_arm(int(sys.argv[1]) if len(sys.argv) > 1 else 0,
                   int(sys.argv[2]) if len(sys.argv) > 2 else None)[0])
