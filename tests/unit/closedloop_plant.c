/* closedloop_plant: see closedloop_plant.h. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "armctl/la.h"
#include "armctl/rot.h"
#include "closedloop_plant.h"
#include "testutil.h"

#define N ARMCTL_NMAX

void plant_open(plant *p, const armctl_model *am)
{
    char path[512], err[1000];
    snprintf(path, sizeof path, "%s/%s.xml", MODELS_DIR, am->name);
    memset(p, 0, sizeof *p);
    p->mm = mj_loadXML(path, NULL, err, sizeof err);
    if (!p->mm)
        fail_msg("mj_loadXML %s: %s", path, err);
    p->d = mj_makeData(p->mm);
    p->am = am;
    p->n = am->ndof;
    p->site = mj_name2id(p->mm, mjOBJ_SITE, "EE");
    assert_true(p->site >= 0);
    int is_arm[64] = {0};
    for (int i = 0; i < p->n; i++) {
        const int j = mj_name2id(p->mm, mjOBJ_JOINT, am->joint_names[i]);
        assert_true(j >= 0 && j < 64);
        is_arm[j] = 1;
        p->qadr[i] = p->mm->jnt_qposadr[j];
        p->vadr[i] = p->mm->jnt_dofadr[j];
        p->act[i] = -1;
        for (int a = 0; a < p->mm->nu; a++)
            if (p->mm->actuator_trntype[a] == mjTRN_JOINT && p->mm->actuator_trnid[2 * a] == j)
                p->act[i] = a;
        assert_true(p->act[i] >= 0);
        p->mm->actuator_ctrllimited[p->act[i]] = 0;
    }
    /* every other joint: held at its reference pose (qpos0) */
    for (int j = 0; j < p->mm->njnt; j++) {
        if (is_arm[j])
            continue;
        assert_true(p->mm->jnt_type[j] == mjJNT_HINGE || p->mm->jnt_type[j] == mjJNT_SLIDE);
        const int k = p->nhold++;
        assert_true(k < 32);
        p->hq[k] = p->mm->jnt_qposadr[j];
        p->hv[k] = p->mm->jnt_dofadr[j];
        p->href[k] = p->mm->qpos0[p->hq[k]];
        p->hkp[k] = HOLD_KP;
        p->mm->dof_damping[p->hv[k]] += HOLD_KD; /* implicit in mj_step's Euler */
    }
}

void plant_close(plant *p)
{
    mj_deleteData(p->d);
    mj_deleteModel(p->mm);
}

void plant_reset(plant *p, const double q[], const double dq[])
{
    mj_resetData(p->mm, p->d);
    for (int i = 0; i < p->n; i++) {
        p->d->qpos[p->qadr[i]] = q[i];
        p->d->qvel[p->vadr[i]] = dq ? dq[i] : 0.0;
    }
    mj_forward(p->mm, p->d);
}

void plant_state(const plant *p, double q[], double dq[])
{
    for (int i = 0; i < p->n; i++) {
        q[i] = p->d->qpos[p->qadr[i]];
        dq[i] = p->d->qvel[p->vadr[i]];
    }
}

void plant_step(plant *p, const double u[])
{
    for (int i = 0; i < p->n; i++)
        p->d->ctrl[p->act[i]] = u[i];
    for (int k = 0; k < p->nhold; k++)
        p->d->qfrc_applied[p->hv[k]] = -p->hkp[k] * (p->d->qpos[p->hq[k]] - p->href[k]);
    mj_step(p->mm, p->d);
}

void plant_ee(plant *p, double x[3], double quat[4])
{
    mj_forward(p->mm, p->d);
    for (int i = 0; i < 3; i++)
        x[i] = p->d->site_xpos[3 * p->site + i];
    double R[9];
    for (int i = 0; i < 9; i++)
        R[i] = p->d->site_xmat[9 * p->site + i];
    assert_int_equal(armctl_rot_mat_to_quat(R, quat), ARMCTL_OK);
}

/* sigma_min of the controlled rows of J(q). */
static double smin(const armctl_model *m, const int dof[6], const double q[])
{
    double J[6 * N], Js[6 * N], U[36], sv[6], V[6 * N], w[6 * N];
    m->J(q, m->ee_frame, NULL, J);
    int r = 0;
    for (int i = 0; i < 6; i++)
        if (dof[i])
            armctl_la_copy(J + i * m->ndof, m->ndof, Js + (r++) * m->ndof);
    assert_int_equal(armctl_la_svd(Js, r, m->ndof, U, sv, V, w), ARMCTL_OK);
    return sv[r - 1];
}

/* det of the controlled rows of J(q) when they are square. */
static double det_s(const armctl_model *m, const int dof[6], const double q[])
{
    double J[6 * N], Js[36], d;
    m->J(q, m->ee_frame, NULL, J);
    int r = 0;
    for (int i = 0; i < 6; i++)
        if (dof[i])
            armctl_la_copy(J + i * m->ndof, m->ndof, Js + (r++) * m->ndof);
    assert_int_equal(r, m->ndof);
    assert_int_equal(armctl_la_det(Js, r, &d), ARMCTL_OK);
    return d;
}

/* Next accepted target pose [x y z a b g] (rxyz) and its quaternion. With as
 * many task DOF as joints (6-DOF control of a 6-joint arm) the IK branch is
 * fixed by the pose, so the target configuration must also be in the rest
 * posture's branch: det(J_s) keeps one sign along the joint-space segment
 * from the rest posture to it, and sigma_min(J_s) >= 0.05 on it after its
 * first tenth (the Jaco2's rest is itself a wrist singularity). Otherwise reaching the pose means passing through a
 * singularity (a UR5 wrist or elbow flip), which no task-space controller
 * does in bounded time. */
void draw_target(unsigned long long *s, const armctl_model *m, const int dof[6],
                        const double start[3], double pose[6], double quat[4], double qgoal[])
{
    const int rx = armctl_rot_axes_from_string("rxyz");
    for (int tries = 0; tries < 10000; tries++) {
        double q[N], T[16];
        for (int i = 0; i < m->ndof; i++) {
            const double lo = m->joint_limited[i] ? m->q_min[i] : -3.141592653589793;
            const double hi = m->joint_limited[i] ? m->q_max[i] : 3.141592653589793;
            q[i] = lo + (hi - lo) * urand_lcg(s);
        }
        m->T(q, m->ee_frame, T);
        const double d[3] = {T[3] - start[0], T[7] - start[1], T[11] - start[2]};
        if (armctl_la_norm(d, 3) < 0.1)
            continue;
        if (smin(m, dof, q) < 0.05)
            continue;
        int nt = 0;
        for (int i = 0; i < 6; i++)
            nt += dof[i] != 0;
        if (nt == m->ndof) {
            int ok = 1;
            double sign = 0;
            for (int k = 1; k <= 50 && ok; k++) {
                double qs[N];
                for (int i = 0; i < m->ndof; i++)
                    qs[i] = m->q_rest[i] + (k / 50.0) * (q[i] - m->q_rest[i]);
                const double d = det_s(m, dof, qs);
                if (k == 1)
                    sign = d;
                ok = d * sign > 0 && (k < 5 || smin(m, dof, qs) >= 0.05);
            }
            if (!ok)
                continue;
        }
        const double R[9] = {T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]};
        pose[0] = T[3]; pose[1] = T[7]; pose[2] = T[11];
        assert_int_equal(armctl_rot_mat_to_euler(R, rx, pose + 3), ARMCTL_OK);
        assert_int_equal(armctl_rot_mat_to_quat(R, quat), ARMCTL_OK);
        memcpy(qgoal, q, sizeof(double) * m->ndof);
        return;
    }
    fail_msg("no target accepted");
}

