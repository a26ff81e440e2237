/* armsim_plant: the simulated arm (see armsim_plant.h). */
#define _XOPEN_SOURCE 700   /* realpath */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "armsim_plant.h"

static int fail(char *err, size_t errlen, const char *msg, const char *arg)
{
    snprintf(err, errlen, "%s%s%s", msg, arg ? ": " : "", arg ? arg : "");
    return -1;
}

static int ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && !strcmp(s + n - k, suffix);
}

static int is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

int armsim_resolve_model(const char *arm, const char *models_dir, const char *repo,
                         const char *python, const char *tmpdir, char *out, size_t outlen,
                         char *err, size_t errlen)
{
    int is_path = strchr(arm, '/') != NULL || ends_with(arm, ".xml") || ends_with(arm, ".urdf") ||
                  ends_with(arm, ".toml");
    if (!is_path) {
        /* a shipped arm: sim/models/NAME.xml */
        if (strspn(arm, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != strlen(arm) ||
            !*arm)
            return fail(err, errlen, "bad arm name (expected a shipped arm or a model file)", arm);
        if ((size_t)snprintf(out, outlen, "%s/%s.xml", models_dir, arm) >= outlen)
            return fail(err, errlen, "arm name too long", arm);
        if (!is_file(out)) {
            snprintf(err, errlen, "no shipped arm '%s' (no %s) and no such model file", arm, out);
            return -1;
        }
        return 0;
    }
    if (!is_file(arm))
        return fail(err, errlen, "no such model file", arm);
    if (ends_with(arm, ".xml")) {
        if ((size_t)snprintf(out, outlen, "%s", arm) >= outlen)
            return fail(err, errlen, "model path too long", arm);
        return 0;
    }
    if (!ends_with(arm, ".urdf") && !ends_with(arm, ".toml"))
        return fail(err, errlen, "unsupported model file type (expected .xml, .urdf or .dh.toml)", arm);
    /* URDF / DH table: codegen's converter writes the equivalent MJCF, the same
     * one the generated dynamics of this file come from */
    {
        char abs_arm[1024];
        pid_t pid;
        int st;
        if (!realpath(arm, abs_arm))
            return fail(err, errlen, "cannot resolve model path", arm);
        if ((size_t)snprintf(out, outlen, "%s/model.xml", tmpdir) >= outlen)
            return fail(err, errlen, "temporary path too long", tmpdir);
        fflush(NULL);
        pid = fork();
        if (pid < 0)
            return fail(err, errlen, "fork failed", strerror(errno));
        if (pid == 0) {
            char pp[1200];
            snprintf(pp, sizeof pp, "%s", repo);
            setenv("PYTHONPATH", pp, 1);
            if (chdir(repo) != 0)
                _exit(126);
            execl(python, python, "-m", "codegen.convert", abs_arm, "-o", out, (char *)NULL);
            _exit(127);
        }
        if (waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
            snprintf(err, errlen, "%s -m codegen.convert %s failed (exit %d; its message is above)",
                     python, arm, WIFEXITED(st) ? WEXITSTATUS(st) : -1);
            return -1;
        }
    }
    return 0;
}

/* Is body b on the path from the world to body `tip`? */
static int on_chain(const mjModel *m, int b, int tip)
{
    for (int x = tip; x > 0; x = m->body_parentid[x])
        if (x == b)
            return 1;
    return 0;
}

static int actuator_of(const mjModel *m, int j, double *gear)
{
    for (int a = 0; a < m->nu; a++)
        if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) {
            if (gear)
                *gear = m->actuator_gear[6 * a];
            return a;
        }
    return -1;
}

int armsim_plant_open(armsim_plant *p, const char *path, double dt, double safe_damping,
                      char *err, size_t errlen)
{
    char lerr[1000] = "";
    mjModel *m;
    memset(p, 0, sizeof *p);
    p->wrench_body = -1;
    if (!(dt > 0) || !isfinite(dt))
        return fail(err, errlen, "dt must be > 0", NULL);
    snprintf(p->path, sizeof p->path, "%s", path);
    m = mj_loadXML(path, NULL, lerr, sizeof lerr);
    if (!m) {
        snprintf(err, errlen, "MuJoCo cannot load %s: %s", path, lerr);
        return -1;
    }
    p->m = m;
    m->opt.timestep = dt;
    p->ee_site = mj_name2id(m, mjOBJ_SITE, "EE");
    if (p->ee_site < 0) {
        armsim_plant_close(p);
        return fail(err, errlen, "the model has no site named EE (the end effector)", path);
    }
    p->ee_body = m->site_bodyid[p->ee_site];
    for (int j = 0; j < m->njnt; j++) {
        int t = m->jnt_type[j];
        if (t != mjJNT_HINGE && t != mjJNT_SLIDE) {
            armsim_plant_close(p);
            return fail(err, errlen, "ball and free joints are not supported", mj_id2name(m, mjOBJ_JOINT, j));
        }
        /* joints are numbered in qpos order (MuJoCo's depth-first tree) */
        if (on_chain(m, m->jnt_bodyid[j], p->ee_body)) {
            if (p->n == ARMSIM_NMAX) {
                armsim_plant_close(p);
                return fail(err, errlen, "more than 16 arm joints", path);
            }
            p->jnt[p->n] = j;
            p->qadr[p->n] = m->jnt_qposadr[j];
            p->dadr[p->n] = m->jnt_dofadr[j];
            p->act[p->n] = actuator_of(m, j, &p->gear[p->n]);
            if (p->act[p->n] >= 0 && p->gear[p->n] == 0) {
                armsim_plant_close(p);
                return fail(err, errlen, "an arm actuator has gear 0", mj_id2name(m, mjOBJ_JOINT, j));
            }
            p->damping0[p->n] = m->dof_damping[p->dadr[p->n]];
            p->n++;
        } else {
            int h = p->nh;
            double r0, r1;
            if (h == ARMSIM_HMAX) {
                armsim_plant_close(p);
                return fail(err, errlen, "more than 8 joints off the arm chain", path);
            }
            p->hjnt[h] = j;
            p->hqadr[h] = m->jnt_qposadr[j];
            p->hdadr[h] = m->jnt_dofadr[j];
            p->hact[h] = actuator_of(m, j, NULL);
            p->hlimited[h] = m->jnt_limited[j];
            r0 = p->hmin[h] = m->jnt_range[2 * j];
            r1 = p->hmax[h] = m->jnt_range[2 * j + 1];
            p->href[h] = m->qpos0[p->hqadr[h]];
            p->hopen[h] = !p->hlimited[h] ? p->href[h]
                          : (fabs(r0 - p->href[h]) > fabs(r1 - p->href[h]) ? r0 : r1);
            p->nh++;
        }
    }
    if (p->n == 0) {
        armsim_plant_close(p);
        return fail(err, errlen, "no joint between the world and the EE site", path);
    }
    p->d = mj_makeData(m);
    if (!p->d) {
        armsim_plant_close(p);
        return fail(err, errlen, "mj_makeData failed", NULL);
    }
    p->key_rest = mj_name2id(m, mjOBJ_KEY, "rest");
    p->safe_damping = safe_damping;
    /* the hand's stiff PD lives in the model's passive forces */
    for (int h = 0; h < p->nh; h++) {
        m->jnt_stiffness[p->hjnt[h]] = ARMSIM_HAND_KP;
        m->dof_damping[p->hdadr[h]] = ARMSIM_HAND_KV;
    }
    armsim_plant_reset(p);
    return 0;
}

void armsim_plant_close(armsim_plant *p)
{
    if (p->d)
        mj_deleteData(p->d);
    if (p->m)
        mj_deleteModel(p->m);
    p->d = NULL;
    p->m = NULL;
}

void armsim_plant_hand(armsim_plant *p, int mode, const double *q)
{
    for (int h = 0; h < p->nh; h++) {
        double t = p->href[h];
        if (mode == 1)
            t = p->hopen[h];
        else if (mode == 3)
            t = q[h];
        p->htarget[h] = t;
        p->m->qpos_spring[p->hqadr[h]] = t;
    }
    p->hand_commanded = mode != 0;
}

void armsim_plant_wrench(armsim_plant *p, int body, const double w[6])
{
    if (p->wrench_body > 0)
        memset(p->d->xfrc_applied + 6 * p->wrench_body, 0, 6 * sizeof(mjtNum));
    p->wrench_body = -1;
    memset(p->wrench, 0, sizeof p->wrench);
    if (body > 0 && body < p->m->nbody) {
        p->wrench_body = body;
        memcpy(p->wrench, w, sizeof p->wrench);
        memcpy(p->d->xfrc_applied + 6 * body, w, 6 * sizeof(mjtNum));
    }
}

void armsim_plant_reset(armsim_plant *p)
{
    double t = p->d->time;
    if (p->key_rest >= 0)
        mj_resetDataKeyframe(p->m, p->d, p->key_rest);
    else
        mj_resetData(p->m, p->d);
    p->d->time = t;
    armsim_plant_hand(p, 0, NULL);
    armsim_plant_wrench(p, -1, NULL);
    memset(p->tau_applied, 0, sizeof p->tau_applied);
    mj_forward(p->m, p->d);
}

void armsim_plant_step(armsim_plant *p, const double *tau)
{
    mjModel *m = p->m;
    mjData *d = p->d;
    for (int i = 0; i < p->n; i++) {
        double u = tau ? tau[i] : 0.0;
        int a = p->act[i];
        /* torque mode keeps the model's own damping; the safe action adds its own */
        m->dof_damping[p->dadr[i]] = tau ? p->damping0[i] : p->damping0[i] + p->safe_damping;
        if (a >= 0) {
            d->ctrl[a] = u / p->gear[i];
            d->qfrc_applied[p->dadr[i]] = 0;
        } else {
            d->qfrc_applied[p->dadr[i]] = u;
        }
    }
    for (int h = 0; h < p->nh; h++)
        if (p->hact[h] >= 0)
            d->ctrl[p->hact[h]] = 0;  /* the PD holds the hand, not its motors */
    mj_step(m, d);
    /* what acted on each arm joint: motor force after ctrlrange clamping, plus
     * qfrc_applied (zero torque in the safe action; its damping is passive) */
    for (int i = 0; i < p->n; i++)
        p->tau_applied[i] = d->qfrc_actuator[p->dadr[i]] + d->qfrc_applied[p->dadr[i]];
}

void armsim_plant_read(const armsim_plant *p, double *q, double *dq, double *hand_q)
{
    for (int i = 0; i < p->n; i++) {
        q[i] = p->d->qpos[p->qadr[i]];
        dq[i] = p->d->qvel[p->dadr[i]];
    }
    for (int h = 0; h < p->nh && hand_q; h++)
        hand_q[h] = p->d->qpos[p->hqadr[h]];
}
