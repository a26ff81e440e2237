"""Write a serial MJCF arm in the plainest MJCF (radian quats, explicit joint axes and
inertials, no defaults or classes), for bench-pinocchio.

Why: Pinocchio's MJCF parser reads the shipped arms' files as MuJoCo does, but not
every form tests/codegen/randarm.py uses (degree angles with eulerseq, xyaxes,
zaxis, default classes...). codegen's own parser (codegen/mjcf.py, checked
against MuJoCo by tests/codegen) resolves all of them into its IR, and this
prints that IR back with one form per attribute: the same arm, so armctl's
library generated from the original file is compared and timed against
Pinocchio on this one. Serial arms only (no lumped side bodies). Sites are
left out: Pinocchio 4.1's parser keeps a site's position but not its
orientation, so bench-pinocchio compares and times these arms at their last
body's frame (bench_pinocchio's FRAME argument). World-fixed bodies before
the first joint are folded into the first moving body's pose: Pinocchio 4.1's
parser drops a joint-less root body's placement (the whole arm moved by the
randarm base's offset: T off, J, M, g, C dq unchanged).

Usage: pinocchio_model.py IN.xml OUT.xml
"""
import pathlib
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from codegen import mjcf, sources  # noqa: E402
from codegen.rotations import qmul  # noqa: E402


def f(v):
    return " ".join("%.17g" % x for x in v)


def qrot(q, v):
    """v rotated by unit quaternion q [w x y z]."""
    w, x, y, z = q
    p = qmul(qmul(q, (0.0,) + tuple(v)), (w, -x, -y, -z))
    return p[1:]


def main():
    src, out = sys.argv[1], sys.argv[2]
    arm = mjcf.parse(sources.to_mjcf(src), src, ee="EE", name="x")
    if any(b.lumped for b in arm.bodies):
        raise SystemExit("pinocchio_model: %s has lumped side bodies; serial arms only" % src)
    L = ['<mujoco model="%s">' % arm.model, '  <compiler angle="radian" inertiafromgeom="false"/>',
         '  <option gravity="%s"/>' % f(arm.gravity), "  <worldbody>"]
    ind = "    "
    # world-fixed bodies before the first joint are folded into the first moving body's pose
    # (Pinocchio 4.1's parser drops a joint-less root body's placement; their mass is the world's)
    first = next(i for i, b in enumerate(arm.bodies) if b.joints)
    qa, pa = (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for b in arm.bodies[:first]:
        r = qrot(qa, b.pos)
        pa = tuple(pa[k] + r[k] for k in range(3))
        qa = qmul(qa, b.quat)
    written = 0
    for bi, b in enumerate(arm.bodies):
        if bi < first:
            continue
        pos, quat, joints = tuple(b.pos), tuple(b.quat), b.joints
        if bi == first:
            r = qrot(qa, pos)
            pos, quat = tuple(pa[k] + r[k] for k in range(3)), qmul(qa, quat)
        written += 1
        L.append('%s<body name="%s" pos="%s" quat="%s">' % (ind, b.name, f(pos), f(quat)))
        if b.inertial is not None:
            i = b.inertial
            L.append('%s  <inertial pos="%s" quat="%s" mass="%.17g" diaginertia="%s"/>'
                     % (ind, f(i.pos), f(i.quat), i.mass, f(i.diag)))
        for j in joints:
            L.append('%s  <joint name="%s" type="%s" axis="%s" pos="%s" ref="%.17g"/>'
                     % (ind, j.name, j.kind, f(j.axis), f(j.pos), j.ref))
        ind += "  "
    for _ in range(written):
        ind = ind[:-2]
        L.append(ind + "</body>")
    L += ["  </worldbody>", "</mujoco>", ""]
    pathlib.Path(out).write_text("\n".join(L))


if __name__ == "__main__":
    main()
