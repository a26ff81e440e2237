"""World-frame M, g and Cdq: the independent cross-check of dynamics.py, never emitted.

Same recursive algorithms as dynamics.py in other frames: every body inertia
rotated into world axes about the world origin, the world motion axes
(Kinematics.S), composites from the tip, Cdq by RNEA with q'' = 0 and no
gravity on the world twists. tests/codegen/test_codegen_smoke.py
(test_world_and_link_frame_dynamics_agree) compares them with the emitted
link-frame ones. They add temporaries to the model's Program after generation.
"""
from codegen.program import ZERO, crf, imul, nmat, num, nvec, sdot


def mass_gravity(k):
    """Set k.inert, k.comp (world spatial inertias, own and composite) and return the
    world-frame (M, g) of Kinematics k."""
    V, p, arm, n = k.V, k.p, k.arm, k.n
    # per-body world inertia about the origin: (m, h = m c, I_O)
    k.inert = []
    for bi, b in enumerate(arm.bodies):
        if bi < k.first_moving or b.mass == 0.0:
            k.inert.append(None)
            continue
        m = num(b.mass)
        R = k.bR[bi]
        c = V.add(k.bp[bi], V.mv(R, nvec(b.com)))
        h = V.scale(c, m)
        IR = V.mm(R, nmat(b.inertia))
        Iw = V.mm(IR, [[R[j][i] for j in range(3)] for i in range(3)])
        cc = V.dot(c, c)
        IO = [[p.let(Iw[i][jj] + m * ((cc if i == jj else ZERO) - c[i] * c[jj])) for jj in range(3)]
              for i in range(3)]
        k.inert.append((m, h, IO))
    # composites from the tip
    nb = len(arm.bodies)
    k.comp = [None] * nb
    acc = None
    for bi in range(nb - 1, -1, -1):
        x = k.inert[bi]
        if x is not None:
            acc = x if acc is None else (p.let(acc[0] + x[0]), V.add(acc[1], x[1]),
                                         [V.add(acc[2][i], x[2][i]) for i in range(3)])
        k.comp[bi] = acc
    # M (composite rigid body), one column per joint
    M = [[ZERO] * n for _ in range(n)]
    for i in range(n):
        Ic = k.comp[k.jbody[i]]
        if Ic is None:
            continue
        F = imul(V, Ic, k.S[i])
        for j in range(i + 1):
            M[i][j] = M[j][i] = sdot(p, k.S[j], F)
    # g (subtree first moments)
    gv = nvec(arm.gravity)
    g = []
    for i in range(n):
        Ic = k.comp[k.jbody[i]]
        if Ic is None:
            g.append(ZERO)
            continue
        m, h, _ = Ic
        W = (V.cross(h, gv), V.scale(gv, m))
        g.append(p.let(-sdot(p, k.S[i], W)))
    return M, g


def coriolis(k):
    """World-frame Cdq of Kinematics k (after mass_gravity(k) and k.twists())."""
    V, p = k.V, k.p
    nb = len(k.arm.bodies)
    F = None
    Fc = [None] * nb
    for bi in range(nb - 1, -1, -1):
        I = k.inert[bi]
        if I is not None:
            f1 = imul(V, I, k.Ab[bi])
            f2 = crf(V, k.Vb[bi], imul(V, I, k.Vb[bi]))
            fb = (V.add(f1[0], f2[0]), V.add(f1[1], f2[1]))
            F = fb if F is None else (V.add(F[0], fb[0]), V.add(F[1], fb[1]))
        Fc[bi] = F
    return [ZERO if Fc[k.jbody[i]] is None else sdot(p, k.S[i], Fc[k.jbody[i]]) for i in range(k.n)]


def world_dynamics(k):
    """(M, g, Cdq) in world frames of a gen.Model k."""
    from codegen import symbolic as sym
    with sym.building():
        M, g = mass_gravity(k)
        return M, g, coriolis(k)
