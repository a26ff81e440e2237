/* demo_pd: the `make demo` program.
 *
 * A two-link arm in a vertical plane (sim/models/demo_vertical2.xml) is
 * simulated by MuJoCo 2.2 (the plant) and driven by a C joint-space PD loop
 * with gravity compensation (demo_ctrl.c) that knows the arm only through an
 * armctl_model descriptor (demo_arm.c), never through MuJoCo. It runs:
 *   1. PD + g(q) from the start to the target posture (must converge);
 *   2. the same PD without g(q) (it sags below the target);
 *   3. zero torque from the start posture (the arm falls);
 * each for the same simulated time, prints a summary, and renders the start
 * and end postures of run 1 side by side (OSMesa, sim/render) into a PNG.
 * Exit status: 0 converged, 1 not converged, 2 usage / model / render error.
 *
 * Trade-off: the controller runs every physics step (1 kHz) in the same
 * process, so there is no transport delay; the daemon replaces this later. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "armsim_png.h"
#include "armsim_render.h"
#include "demo_arm.h"
#include "demo_ctrl.h"

#define NDOF 2
#define NTRACE 24          /* EE samples of the fall drawn in the start panel */
#define TRACE_DT 0.025     /* s between them */

enum run_mode { RUN_PD_GRAVITY = 0, RUN_PD_ONLY = 1, RUN_ZERO_TORQUE = 2 };

typedef struct demo_options {
    const char *model_path, *png_path;
    double duration;          /* simulated s */
    double tol;               /* convergence tolerance on max |q* - q|, rad */
    double q_start[NDOF], q_target[NDOF];
    demo_pd_config pd;
    int render, quality;
} demo_options;

typedef struct run_result {
    double q[NDOF], dq[NDOF];  /* final state */
    double ee[3];              /* final EE site position, m */
    double ee0[3];             /* initial EE site position, m */
    double err;                /* final max_i |wrap(q*_i - q_i)|, rad */
    double max_tau;            /* max |u| applied, N.m */
    double max_drop;           /* max over time of ee0.z - ee.z, m */
    int max_ncon;              /* most contacts seen at once (0 expected) */
    int status;                /* first non-OK controller status, else ARMCTL_OK */
    double trace[NTRACE][3];   /* EE positions every TRACE_DT s from t = TRACE_DT */
    int ntrace;
} run_result;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: demo_pd MODEL.xml OUT.png [options]\n"
            "  --duration S     simulated time per run, s (default 3)\n"
            "  --tol RAD        convergence tolerance, max joint error, rad (default 1e-3)\n"
            "  --start A,B      start posture, rad (default 0,0: arm horizontal)\n"
            "  --target A,B     target posture, rad (default 1.0,-0.7)\n"
            "  --kp A,B         position gains, N.m/rad (default 60,30)\n"
            "  --kv A,B         velocity gains, N.m.s/rad (default 8,3)\n"
            "  --no-render      skip the PNG\n"
            "  --quality        render with shadows and reflections (slower)\n");
}

/* Parse "a,b" into v[2]. Returns 0 or -1. */
static int parse_pair(const char *s, double v[NDOF])
{
    char *end;
    v[0] = strtod(s, &end);
    if (end == s || *end != ',')
        return -1;
    s = end + 1;
    v[1] = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(v[0]) || !isfinite(v[1]))
        return -1;
    return 0;
}

static int parse_args(int argc, char **argv, demo_options *o)
{
    int i, npos = 0;
    memset(o, 0, sizeof *o);
    o->duration = 3.0;
    o->tol = 1e-3;
    o->q_target[0] = 1.0;
    o->q_target[1] = -0.7;
    o->pd.kp[0] = 60.0;
    o->pd.kp[1] = 30.0;
    o->pd.kv[0] = 8.0;
    o->pd.kv[1] = 3.0;
    o->render = 1;
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = (i + 1 < argc) ? argv[i + 1] : NULL;
        char *end = NULL;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            exit(0);
        } else if (strcmp(a, "--no-render") == 0) {
            o->render = 0;
        } else if (strcmp(a, "--quality") == 0) {
            o->quality = 1;
        } else if (strncmp(a, "--", 2) == 0) {
            if (val == NULL)
                return -1;
            ++i;
            if (strcmp(a, "--duration") == 0) {
                o->duration = strtod(val, &end);
                if (*end != '\0' || !(o->duration > 0.0 && o->duration < 1e4))
                    return -1;
            } else if (strcmp(a, "--tol") == 0) {
                o->tol = strtod(val, &end);
                if (*end != '\0' || !(o->tol > 0.0))
                    return -1;
            } else if (strcmp(a, "--start") == 0) {
                if (parse_pair(val, o->q_start))
                    return -1;
            } else if (strcmp(a, "--target") == 0) {
                if (parse_pair(val, o->q_target))
                    return -1;
            } else if (strcmp(a, "--kp") == 0) {
                if (parse_pair(val, o->pd.kp) || o->pd.kp[0] < 0 || o->pd.kp[1] < 0)
                    return -1;
            } else if (strcmp(a, "--kv") == 0) {
                if (parse_pair(val, o->pd.kv) || o->pd.kv[0] < 0 || o->pd.kv[1] < 0)
                    return -1;
            } else {
                return -1;
            }
        } else if (npos == 0) {
            o->model_path = a;
            ++npos;
        } else if (npos == 1) {
            o->png_path = a;
            ++npos;
        } else {
            return -1;
        }
    }
    if (npos < 1 || (o->render && npos < 2))
        return -1;
    return 0;
}

/* Simulate one run from o->q_start for o->duration; fills *res. */
static void simulate(const mjModel *m, mjData *d, int ee_site, const demo_options *o,
                     enum run_mode mode, run_result *res)
{
    long k, nsteps = lround(o->duration / m->opt.timestep);
    demo_pd_config pd = o->pd;
    int i;

    memset(res, 0, sizeof *res);
    pd.gravity = (mode == RUN_PD_GRAVITY);
    mj_resetData(m, d);
    for (i = 0; i < NDOF; ++i)
        d->qpos[i] = o->q_start[i];
    mj_forward(m, d);
    memcpy(res->ee0, d->site_xpos + 3 * ee_site, sizeof res->ee0);

    for (k = 0; k < nsteps; ++k) {
        double u[NDOF] = {0.0, 0.0};
        if (mode != RUN_ZERO_TORQUE) {
            /* The controller sees only the state, never m or d. */
            double q[NDOF], dq[NDOF];
            int rc;
            for (i = 0; i < NDOF; ++i) {
                q[i] = d->qpos[i];
                dq[i] = d->qvel[i];
            }
            rc = demo_pd_control(&demo_vertical2_model, &pd, q, dq, o->q_target, u);
            if (rc != ARMCTL_OK && res->status == ARMCTL_OK)
                res->status = rc;
        }
        for (i = 0; i < NDOF; ++i) {
            d->ctrl[i] = u[i];
            if (fabs(u[i]) > res->max_tau)
                res->max_tau = fabs(u[i]);
        }
        mj_step(m, d);
        /* mj_step computed positions before integrating: site_xpos is the
         * EE at time k dt (the state the controller just saw). */
        if (res->ntrace < NTRACE &&
            (k + 1) == lround((res->ntrace + 1) * TRACE_DT / m->opt.timestep)) {
            memcpy(res->trace[res->ntrace], d->site_xpos + 3 * ee_site, sizeof res->trace[0]);
            ++res->ntrace;
        }
        if (d->ncon > res->max_ncon)
            res->max_ncon = d->ncon;
        if (res->ee0[2] - d->site_xpos[3 * ee_site + 2] > res->max_drop)
            res->max_drop = res->ee0[2] - d->site_xpos[3 * ee_site + 2];
    }
    mj_forward(m, d);   /* positions of the final state, time nsteps dt */
    if (res->ee0[2] - d->site_xpos[3 * ee_site + 2] > res->max_drop)
        res->max_drop = res->ee0[2] - d->site_xpos[3 * ee_site + 2];
    for (i = 0; i < NDOF; ++i) {
        double e = fabs(demo_wrap_angle(o->q_target[i] - d->qpos[i]));
        res->q[i] = d->qpos[i];
        res->dq[i] = d->qvel[i];
        if (e > res->err)
            res->err = e;
    }
    memcpy(res->ee, d->site_xpos + 3 * ee_site, sizeof res->ee);
}

static double dist3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* The descriptor is hand-written: refuse to run if it disagrees with the model file. */
static int check_descriptor(const mjModel *m, mjData *d, const demo_options *o)
{
    double g[NDOF], scale;
    int i;
    if (m->nq != NDOF || m->nv != NDOF || m->nu != NDOF) {
        fprintf(stderr, "demo_pd: model must have 2 joints and 2 actuators (nq=%d nu=%d)\n",
                m->nq, m->nu);
        return -1;
    }
    mj_resetData(m, d);
    d->qpos[0] = 0.37;    /* a generic posture (no zero of g), dq = 0 */
    d->qpos[1] = -0.81;
    mj_forward(m, d);
    demo_vertical2_g(d->qpos, g);
    scale = fabs(d->qfrc_bias[0]) + fabs(d->qfrc_bias[1]) + 1e-300;
    for (i = 0; i < NDOF; ++i) {
        if (fabs(g[i] - d->qfrc_bias[i]) > 1e-9 * scale) {
            fprintf(stderr,
                    "demo_pd: hand-written g(q) disagrees with %s (joint %d: %.17g vs qfrc_bias "
                    "%.17g); update sim/demo/demo_arm.h\n",
                    o->model_path, i, g[i], d->qfrc_bias[i]);
            return -1;
        }
    }
    return 0;
}

/* Render start and end postures of the controlled run side by side into o->png_path. */
static int render_png(const mjModel *m, mjData *d, const demo_options *o, const run_result *ctl,
                      const run_result *nog, const run_result *fall, const double ee_target[3],
                      double *render_s)
{
    armsim_render r;
    armsim_render_marker marks[1 + NTRACE];   /* target ghost, then the fall trace */
    armsim_render_marker sag[3];              /* ghost arm of the PD run without g(q) */
    int body1 = mj_name2id(m, mjOBJ_BODY, "link1"), body2 = mj_name2id(m, mjOBJ_BODY, "link2");
    int ee_site = mj_name2id(m, mjOBJ_SITE, "EE");
    armsim_render_text txt[2];
    unsigned char *frame, *image;
    char top[160], topr[200], bottom[200];
    int rc, w, h, W, i;
    double t0 = now_s();

    rc = armsim_render_open(&r, m, 0, 0, "front", o->quality);
    if (rc != ARMCTL_OK) {
        fprintf(stderr, "demo_pd: cannot open renderer: %s\n", armctl_strerror(rc));
        return rc;
    }
    w = r.width;
    h = r.height;
    W = 2 * w + 4;   /* two panels and a 4-pixel divider */
    frame = malloc((size_t)w * (size_t)h * 3u);
    image = malloc((size_t)W * (size_t)h * 3u);
    if (frame == NULL || image == NULL) {
        free(frame);
        free(image);
        armsim_render_close(&r);
        return ARMCTL_ESIZE;
    }
    memset(image, 40, (size_t)W * (size_t)h * 3u);   /* dark divider */

    memset(marks, 0, sizeof marks);
    memset(sag, 0, sizeof sag);
    /* The target EE position as a green ghost. */
    memcpy(marks[0].pos, ee_target, sizeof marks[0].pos);
    marks[0].radius = 0.05;
    marks[0].rgba[0] = 0.1f;
    marks[0].rgba[1] = 0.9f;
    marks[0].rgba[2] = 0.2f;
    marks[0].rgba[3] = 0.4f;
    /* Where the EE goes without any torque: small red dots, every TRACE_DT s. */
    for (i = 0; i < fall->ntrace; ++i) {
        memcpy(marks[1 + i].pos, fall->trace[i], sizeof marks[0].pos);
        marks[1 + i].radius = 0.012;
        marks[1 + i].rgba[0] = 0.9f;
        marks[1 + i].rgba[1] = 0.1f;
        marks[1 + i].rgba[2] = 0.1f;
        marks[1 + i].rgba[3] = 0.8f;
    }

    /* Ghost of the sagged arm (PD without g): two capsules, from the plant's kinematics. */
    mj_resetData(m, d);
    for (i = 0; i < NDOF; ++i)
        d->qpos[i] = nog->q[i];
    mj_kinematics(m, d);
    if (body1 >= 0 && body2 >= 0 && ee_site >= 0) {
        memcpy(sag[0].pos, d->xpos + 3 * body1, sizeof sag[0].pos);
        memcpy(sag[0].to, d->xpos + 3 * body2, sizeof sag[0].to);
        memcpy(sag[1].pos, d->xpos + 3 * body2, sizeof sag[1].pos);
        memcpy(sag[1].to, d->site_xpos + 3 * ee_site, sizeof sag[1].to);
        for (i = 0; i < 2; ++i) {
            sag[i].to_valid = 1;
            sag[i].radius = 0.02;
            sag[i].rgba[0] = 0.85f;
            sag[i].rgba[1] = 0.15f;
            sag[i].rgba[2] = 0.15f;
            sag[i].rgba[3] = 0.35f;
        }
    }
    sag[2] = marks[0];   /* the target ghost as well (filled in above) */

    /* Panel 1: start posture. */
    mj_resetData(m, d);
    for (i = 0; i < NDOF; ++i)
        d->qpos[i] = o->q_start[i];
    mj_forward(m, d);
    snprintf(top, sizeof top, "START  t = 0 s\ntarget EE\nzero torque");
    snprintf(topr, sizeof topr,
             "q = (%.2f, %.2f) rad\ngreen ghost\nred dots every %.0f ms: EE falls %.2f m",
             o->q_start[0], o->q_start[1], 1e3 * TRACE_DT, fall->max_drop);
    snprintf(bottom, sizeof bottom, "MuJoCo %s plant, armctl C controller", mj_versionString());
    txt[0].gridpos = mjGRID_TOPLEFT;
    txt[0].font = mjFONT_SHADOW;
    txt[0].left = top;
    txt[0].right = topr;
    txt[1].gridpos = mjGRID_BOTTOMRIGHT;
    txt[1].font = mjFONT_NORMAL;
    txt[1].left = bottom;
    txt[1].right = NULL;
    rc = armsim_render_frame(&r, m, d, marks, 1 + fall->ntrace, txt, 2, frame);
    if (rc == ARMCTL_OK) {
        armsim_render_blit(image, W, h, frame, w, h, 0, 0);

        /* Panel 2: end posture of the controlled run. */
        mj_resetData(m, d);
        for (i = 0; i < NDOF; ++i) {
            d->qpos[i] = ctl->q[i];
            d->qvel[i] = ctl->dq[i];
        }
        mj_forward(m, d);
        snprintf(top, sizeof top, "END  t = %.2f s\ntarget\njoint error", o->duration);
        snprintf(topr, sizeof topr,
                 "q = (%.2f, %.2f) rad, PD + gravity comp\nq = (%.2f, %.2f) rad\n%.1e rad (tol %.0e)",
                 ctl->q[0], ctl->q[1], o->q_target[0], o->q_target[1], ctl->err, o->tol);
        snprintf(bottom, sizeof bottom, "red ghost: same PD without g(q), sags %.3f rad",
                 nog->err);
        rc = armsim_render_frame(&r, m, d, sag, 3, txt, 2, frame);
        if (rc == ARMCTL_OK)
            armsim_render_blit(image, W, h, frame, w, h, w + 4, 0);
    }
    armsim_render_close(&r);
    if (rc == ARMCTL_OK)
        rc = armsim_png_write(o->png_path, image, W, h);
    if (rc != ARMCTL_OK)
        fprintf(stderr, "demo_pd: cannot write %s: %s\n", o->png_path, armctl_strerror(rc));
    free(frame);
    free(image);
    *render_s = now_s() - t0;
    return rc;
}

int main(int argc, char **argv)
{
    char err[1000] = "";
    demo_options o;
    run_result ctl, nog, fall;
    mjModel *m;
    mjData *d;
    int ee_site, converged, i;
    double t0, sim_s, render_s = 0.0, fall_dev = 0.0, ee_target[3];

    if (parse_args(argc, argv, &o) != 0) {
        usage(stderr);
        return 2;
    }
    m = mj_loadXML(o.model_path, NULL, err, sizeof err);
    if (m == NULL) {
        fprintf(stderr, "demo_pd: cannot load %s: %s\n", o.model_path, err);
        return 2;
    }
    d = mj_makeData(m);
    ee_site = mj_name2id(m, mjOBJ_SITE, "EE");
    if (ee_site < 0 || check_descriptor(m, d, &o) != 0) {
        if (ee_site < 0)
            fprintf(stderr, "demo_pd: model has no site named EE\n");
        mj_deleteData(d);
        mj_deleteModel(m);
        return 2;
    }

    t0 = now_s();
    simulate(m, d, ee_site, &o, RUN_PD_GRAVITY, &ctl);
    simulate(m, d, ee_site, &o, RUN_PD_ONLY, &nog);
    simulate(m, d, ee_site, &o, RUN_ZERO_TORQUE, &fall);
    sim_s = now_s() - t0;
    for (i = 0; i < NDOF; ++i)
        if (fabs(fall.q[i] - o.q_start[i]) > fall_dev)
            fall_dev = fabs(fall.q[i] - o.q_start[i]);
    converged = ctl.status == ARMCTL_OK && ctl.err <= o.tol;

    /* Target EE position from the plant's kinematics (for reporting and display only). */
    mj_resetData(m, d);
    for (i = 0; i < NDOF; ++i)
        d->qpos[i] = o.q_target[i];
    mj_kinematics(m, d);
    memcpy(ee_target, d->site_xpos + 3 * ee_site, sizeof ee_target);

    printf("armctl demo: two-link vertical arm %s, MuJoCo %s, dt = %g s, %.3f s simulated per run\n",
           o.model_path, mj_versionString(), m->opt.timestep, o.duration);
    printf("  start q = (%.4f, %.4f) rad, target q = (%.4f, %.4f) rad, kp = (%g, %g), kv = (%g, %g)\n",
           o.q_start[0], o.q_start[1], o.q_target[0], o.q_target[1], o.pd.kp[0], o.pd.kp[1],
           o.pd.kv[0], o.pd.kv[1]);
    printf("PD + gravity comp:   final_joint_error_rad=%.3e tol_rad=%.1e ee_error_m=%.3e "
           "max_torque_Nm=%.3f final_speed_rad_s=%.2e q_final=(%.10f,%.10f) -> %s\n",
           ctl.err, o.tol, dist3(ctl.ee, ee_target), ctl.max_tau,
           fmax(fabs(ctl.dq[0]), fabs(ctl.dq[1])), ctl.q[0], ctl.q[1],
           converged ? "CONVERGED" : "NOT CONVERGED");
    printf("PD, no gravity comp: final_joint_error_rad=%.3e ee_error_m=%.3e final_speed_rad_s=%.2e "
           "q_final=(%.10f,%.10f) (gravity pulls it off the target)\n",
           nog.err, dist3(nog.ee, ee_target), fmax(fabs(nog.dq[0]), fabs(nog.dq[1])), nog.q[0],
           nog.q[1]);
    printf("zero torque (fall):  joint_deviation_rad=%.3f ee_drop_m=%.3f max_ee_drop_m=%.3f "
           "q_final=(%.10f,%.10f)\n",
           fall_dev, fall.ee0[2] - fall.ee[2], fall.max_drop, fall.q[0], fall.q[1]);
    if (ctl.status != ARMCTL_OK)
        printf("controller error: %s\n", armctl_strerror(ctl.status));
    printf("contacts_max=%d (0 expected)  wall_time_s: simulate_3_runs=%.3f\n",
           ctl.max_ncon > fall.max_ncon ? ctl.max_ncon : fall.max_ncon, sim_s);

    if (o.render) {
        int rc = render_png(m, d, &o, &ctl, &nog, &fall, ee_target, &render_s);
        if (rc != ARMCTL_OK) {
            mj_deleteData(d);
            mj_deleteModel(m);
            return 2;
        }
        printf("render: png=%s size=%dx%d wall_time_s=%.3f\n", o.png_path,
               2 * m->vis.global.offwidth + 4, m->vis.global.offheight, render_s);
    }
    mj_deleteData(d);
    mj_deleteModel(m);
    return converged ? 0 : 1;
}
