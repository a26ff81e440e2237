/* armctl embedded check: the same computations on the Cortex-M7 target
 * (under QEMU, semihosted output) and on the host, printed so that
 * tests/embedded/test_embedded.py can compare them array by array.
 *
 * For fixed states, targets and gains it prints the arm's T, J, dJ, M, g, C,
 * C dq and osc_terms, OSC steps (6-DOF with a Damping null-space controller
 * in the regular and the pinv branch, 3-DOF with vmax, C dq and ki, the
 * Caccavale orientation error), a Joint step, a Floating step and path
 * rows. The regular states are far from OSC's 1e-3 determinant threshold
 * (the test checks the printed determinants), so both builds take the same
 * branch. Every double is printed as its 64-bit IEEE pattern in hex (no
 * float printf: newlib-nano's would round, and the target has no stdio
 * here). Lines:
 *   H armctl-embedded-check arm=NAME ndof=N nmax=NMAX target=cortex-m7|host
 *   A <name> <count> <hex> ...        one array
 *   S <name> <bytes>                  stack high-water mark of one call (target only)
 *   E armctl-embedded-check <arrays>  the sentinel: output is complete
 * Do not rely on QEMU's exit status: only a sentinel line proves a full run.
 * On the target, the command line argument `trap` instead calls
 * armctl_la_mul with an aliased output, which breaks one of its asserts:
 * the fault handler (startup.c) must report it.
 *
 * Build: -DARM_DESC=<arm>_model; -DARMCTL_EMB_TARGET on the target. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "armctl/joint.h"
#include "armctl/la.h"
#include "armctl/nullspace.h"
#include "armctl/osc.h"
#include "armctl/path.h"

#ifndef ARM_DESC
#error "build with -DARM_DESC=<generated descriptor symbol>"
#endif
extern const armctl_model ARM_DESC;

#ifdef ARMCTL_EMB_TARGET
#include "emb.h"
#define OUT(s) emb_write(s)
#define TARGET_NAME "cortex-m7"
#else
#include <stdio.h>
#define OUT(s) fputs((s), stdout)
#define TARGET_NAME "host"
#endif

#define N ARMCTL_NMAX

static char line[64 + 17 * 64];  /* one array line: at most 64 doubles */
static int n_arrays;
static double work[4096];        /* controller workspace (doubles: 8-byte aligned) */
static double work2[1024];

static char *put_str(char *p, const char *s)
{
    while (*s)
        *p++ = *s++;
    return p;
}

static char *put_uint(char *p, unsigned long v)
{
    char t[24];
    int k = 0;
    do {
        t[k++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    while (k)
        *p++ = t[--k];
    return p;
}

static char *put_hex64(char *p, uint64_t v)
{
    static const char digits[] = "0123456789abcdef";
    for (int sh = 60; sh >= 0; sh -= 4)
        *p++ = digits[(v >> sh) & 0xFu];
    return p;
}

/* One "A name count hex..." line; name is prefix + optional index. */
static void put_array(const char *name, int index, const double *a, int count)
{
    char *p = put_str(line, "A ");
    p = put_str(p, name);
    if (index >= 0) {
        *p++ = '.';
        p = put_uint(p, (unsigned long)index);
    }
    *p++ = ' ';
    p = put_uint(p, (unsigned long)count);
    for (int i = 0; i < count && i < 64; i++) {
        uint64_t bits;
        memcpy(&bits, &a[i], sizeof bits);
        *p++ = ' ';
        p = put_hex64(p, bits);
    }
    *p++ = '\n';
    *p = '\0';
    OUT(line);
    n_arrays++;
}

static void put_scalar(const char *name, int index, double v)
{
    put_array(name, index, &v, 1);
}

/* ---- stack high-water marks (target only) ------------------------------- */

typedef int (*call_fn)(void *ctx);

#ifdef ARMCTL_EMB_TARGET
extern uint32_t _stack_bottom[];
#define PAINT 0xA5C3A5C3u

/* Paints the free stack below this frame, runs f(ctx) and returns how many
 * bytes below the caller's stack pointer f touched (its frame and its
 * callees'): what tests/embedded compares with the static bound of f. */
__attribute__((noinline)) static unsigned long stack_used(call_fn f, void *ctx, int *rc)
{
    uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    uint32_t *top = sp - 16; /* margin below this frame's lowest live word */
    for (uint32_t *w = _stack_bottom; w < top; w++)
        *w = PAINT;
    *rc = f(ctx);
    uint32_t *w = _stack_bottom;
    while (w < top && *w == PAINT)
        w++;
    return (unsigned long)((uintptr_t)sp - (uintptr_t)w);
}
#endif

static int run(const char *name, call_fn f, void *ctx)
{
    int rc;
#ifdef ARMCTL_EMB_TARGET
    unsigned long used = stack_used(f, ctx, &rc);
    char *p = put_str(line, "S ");
    p = put_str(p, name);
    *p++ = ' ';
    p = put_uint(p, used);
    *p++ = '\n';
    *p = '\0';
    OUT(line);
#else
    (void)name;
    rc = f(ctx);
#endif
    return rc;
}

/* ---- fixed inputs ------------------------------------------------------- */

/* Deterministic state k: rest posture plus a few tenths of a radian, inside
 * the joint limits (no random numbers: both builds must see the same bits). */
static void state(const armctl_model *m, int k, double q[], double dq[])
{
    static const double dqv[8] = {0.3, -0.2, 0.25, -0.4, 0.5, -0.1, 0.2, -0.3};
    for (int i = 0; i < m->ndof; i++) {
        const double off = 0.11 * (double)((i * 7 + k * 3) % 9) - 0.4;
        double v = m->q_rest[i] + off;
        if (m->joint_limited[i] && (v < m->q_min[i] || v > m->q_max[i]))
            v = 0.5 * (m->q_min[i] + m->q_max[i]);
        q[i] = v;
        dq[i] = dqv[(i + k) % 8] * (k + 1) * 0.5;
    }
}

/* A configuration where the 6-DOF task Jacobian loses rank (exactly, so the
 * determinant is rounding noise, far below 1e-3): the UR5's wrist
 * singularity (joint 5 at 0: joints 4 and 6 parallel) and the Jaco2
 * stretched straight up (joints 2, 3 at pi: the elbow singularity). */
static int singular_state(const armctl_model *m, double q[], double dq[])
{
    static const double ur5[6] = {0.3, -1.1, 1.3, -0.9, 0.0, 0.4};
    static const double jaco2[6] = {0.3, 3.141592653589793, 3.141592653589793, 0.4, 0.5, 0.6};
    const double *src = NULL;
    if (!strcmp(m->name, "ur5"))
        src = ur5;
    else if (!strcmp(m->name, "jaco2"))
        src = jaco2;
    if (!src || m->ndof != 6)
        return 0;
    for (int i = 0; i < 6; i++) {
        q[i] = src[i];
        dq[i] = 0.1 * (i + 1);
    }
    return 1;
}

/* ---- the calls whose stack is measured ---------------------------------- */

struct osc_call {
    armctl_osc *c;
    const double *q, *dq, *target, *tvel, *offset;
    int frame;
    double *u;
};

static int osc_step(void *ctx)
{
    struct osc_call *a = ctx;
    return armctl_osc_generate(a->c, a->q, a->dq, a->target, a->tvel, a->frame, a->offset, a->u);
}

struct joint_call {
    armctl_joint *c;
    const double *q, *dq, *target;
    double *u;
};

static int joint_step(void *ctx)
{
    struct joint_call *a = ctx;
    return armctl_joint_generate(a->c, a->q, a->dq, a->target, NULL, a->u);
}

struct path_call {
    armctl_path *p;
    double *row;
};

static int path_next(void *ctx)
{
    struct path_call *a = ctx;
    return armctl_path_next(a->p, a->row);
}

/* ---- the check ---------------------------------------------------------- */

static int fails;

static void status(const char *name, int rc)
{
    put_scalar(name, -1, (double)rc);
    if (rc)
        fails++;
}

static void dynamics(const armctl_model *m, int k, const double q[], const double dq[])
{
    const int n = m->ndof;
    const double off[3] = {0.01, -0.02, 0.05};
    double T[16], J[6 * N], dJ[6 * N], M[N * N], g[N], C[N * N], c[N];
    status("rc.T", m->T(q, m->ee_frame, T));
    put_array("T", k, T, 16);
    status("rc.J", m->J(q, m->ee_frame, off, J));
    put_array("J", k, J, 6 * n);
    status("rc.dJ", m->dJ(q, dq, m->ee_frame, off, dJ));
    put_array("dJ", k, dJ, 6 * n);
    m->M(q, M);
    put_array("M", k, M, n * n);
    m->g(q, g);
    put_array("g", k, g, n);
    m->C(q, dq, C);
    put_array("C", k, C, n * n);
    m->Cdq(q, dq, c);
    put_array("Cdq", k, c, n);
    status("rc.osc_terms", m->osc_terms(q, dq, m->ee_frame, off, T, J, M, g, c));
    put_array("osc_terms.T", k, T, 16);
    put_array("osc_terms.J", k, J, 6 * n);
    put_array("osc_terms.M", k, M, n * n);
    put_array("osc_terms.g", k, g, n);
    put_array("osc_terms.cdq", k, c, n);
}

static void osc_case(const armctl_model *m, const char *name, const armctl_osc_config *cfg,
                     const double q[], const double dq[], const double target[6],
                     const double tvel[6], const double offset[3], int steps)
{
    armctl_osc c;
    double u[N];
    int rc = armctl_osc_init(&c, m, cfg, work, sizeof work);
    status("rc.osc_init", rc);
    if (rc)
        return;
    struct osc_call a = {&c, q, dq, target, tvel, offset, m->ee_frame, u};
    for (int s = 0; s < steps; s++) {
        status("rc.osc", run(name, osc_step, &a));
        put_array(name, s, u, m->ndof);
        put_scalar(name, 100 + s, (double)c.singular);
        put_scalar(name, 200 + s, c.det);
    }
}

/* Of the states 0..2, the one whose task-space det(Lambda^-1) under cfg is
 * largest: as far above OSC's 1e-3 threshold as these states get (UR5 ~1e6,
 * Jaco2 ~0.07 for six task DOF), so both builds take the regular branch.
 * Both builds make the same choice (the determinants agree to rounding and
 * are not close to one another). */
static int best_state(const armctl_model *m, const armctl_osc_config *cfg)
{
    armctl_osc_config k = *cfg;
    k.n_null = 0;
    armctl_osc c;
    double q[N], dq[N], u[N];
    const double target[6] = {0, 0, 0, 0, 0, 0};
    int best = 0;
    double best_det = -1.0;
    for (int s = 0; s < 3; s++) {
        state(m, s, q, dq);
        if (armctl_osc_init(&c, m, &k, work, sizeof work) ||
            armctl_osc_generate(&c, q, dq, target, NULL, m->ee_frame, NULL, u))
            continue;
        if (c.det > best_det) {
            best_det = c.det;
            best = s;
        }
    }
    return best;
}

static void controllers(const armctl_model *m)
{
    const int n = m->ndof;
    double q[N], dq[N], qs[N], dqs[N], u[N];

    armctl_null damp;
    status("rc.damping", armctl_null_damping_init(&damp, m, 2.0, 1));

    armctl_osc_config cfg;
    armctl_osc_config_default(&cfg);
    const int six = n >= 6;
    for (int i = 0; i < 6; i++)
        cfg.ctrlr_dof[i] = six || i < 3 ? (i < n) : 0;
    cfg.kp = 50.0;
    cfg.ko = 30.0;
    cfg.n_null = 1;
    cfg.null_controllers[0] = &damp;
    const double target[6] = {0.25, -0.15, 0.45, 0.2, -0.3, 0.5};
    const double tvel[6] = {0.05, 0.0, -0.02, 0.0, 0.1, 0.0};
    const double off[3] = {0.0, 0.0, 0.03};
    const int k = best_state(m, &cfg);
    put_scalar("state", -1, (double)k);
    state(m, k, q, dq);
    osc_case(m, "osc6", &cfg, q, dq, target, NULL, NULL, 1);
    osc_case(m, "osc6.tvel", &cfg, q, dq, target, tvel, off, 1);
    if (singular_state(m, qs, dqs))
        osc_case(m, "osc6.singular", &cfg, qs, dqs, target, NULL, NULL, 1);
    cfg.orientation_algorithm = 1;
    osc_case(m, "osc6.caccavale", &cfg, q, dq, target, NULL, NULL, 1);

    armctl_osc_config c3;
    armctl_osc_config_default(&c3);
    c3.kp = 80.0;
    c3.ki = 0.05;
    c3.use_C = 1;
    c3.use_vmax = 1;
    c3.vmax[0] = 0.2;
    c3.vmax[1] = 0.5;
    osc_case(m, "osc3.vmax", &c3, q, dq, target, NULL, NULL, 3);

    armctl_joint jc;
    armctl_joint_config jcfg;
    armctl_joint_config_default(&jcfg);
    jcfg.kp = 20.0;
    status("rc.joint_init", armctl_joint_init(&jc, m, &jcfg, work, sizeof work));
    double qt[N];
    for (int i = 0; i < n; i++)
        qt[i] = q[i] + 0.2 * (i % 2 ? -1.0 : 1.0) + (i == 0 ? 6.5 : 0.0); /* wraps */
    struct joint_call ja = {&jc, q, dq, qt, u};
    status("rc.joint", run("joint", joint_step, &ja));
    put_array("joint", -1, u, n);

    armctl_floating fl;
    armctl_floating_config fcfg;
    armctl_floating_config_default(&fcfg);
    fcfg.dynamic = 1;
    fcfg.task_space = 1;
    status("rc.floating_init", armctl_floating_init(&fl, m, &fcfg, work, sizeof work));
    status("rc.floating", armctl_floating_generate(&fl, q, dq, u));
    put_array("floating", -1, u, n);
}

static void path(void)
{
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    armctl_path p;
    status("rc.path_pos", armctl_path_pos_ellipse(&pos, 0.5, "xy", 50));
    status("rc.path_vel", armctl_path_vel_gaussian(&vel, 0.001, 3.0, 3.0));
    int rc = armctl_path_init(&p, &pos, &vel, NULL, work2, sizeof work2);
    status("rc.path_init", rc);
    if (rc)
        return;
    armctl_path_request r;
    armctl_path_request_default(&r);
    const double s[3] = {0.1, -0.2, 0.3}, t[3] = {0.25, 0.05, 0.4};
    for (int i = 0; i < 3; i++) {
        r.start_position[i] = s[i];
        r.target_position[i] = t[i];
    }
    r.max_velocity = 0.6;
    r.orientation = ARMCTL_PATH_ORIENT_EULER;
    r.start_orientation[0] = 0.1;
    r.target_orientation[1] = 0.8;
    r.target_orientation[2] = -0.4;
    status("rc.path_generate", armctl_path_generate(&p, &r));
    const int rows = armctl_path_n_timesteps(&p), len = armctl_path_row_len(&p);
    put_scalar("path.rows", -1, (double)rows);
    double row[12];
    struct path_call pa = {&p, row};
    int worst = 0;
    for (int k = 0; k < rows; k++) {
        /* every 7th row and the last are compared; the stack of the first is printed */
        const int r = k == 0 ? run("path_next", path_next, &pa) : path_next(&pa);
        if (r)
            worst = r;
        if (k % 7 == 0 || k == rows - 1)
            put_array("path.row", k, row, len);
    }
    status("rc.path_next", worst);
    status("rc.path_sample", armctl_path_sample(&p, 0.123456, row));
    put_array("path.sample", -1, row, len);
}

int main(void)
{
    const armctl_model *m = &ARM_DESC;
#ifdef ARMCTL_EMB_TARGET
    char cmd[64];
    const int len = emb_cmdline(cmd, (int)sizeof cmd);
    if (len > 0 && strstr(cmd, "trap")) {
        double A[4] = {1, 2, 3, 4}, B[4] = {1, 0, 0, 1};
        OUT("T calling armctl_la_mul with C == A (breaks its assert)\n");
        armctl_la_mul(A, B, 2, 2, 2, A);
        OUT("T no trap\n");
        return 1;
    }
#endif
    char *p = put_str(line, "H armctl-embedded-check arm=");
    p = put_str(p, m->name);
    p = put_str(p, " ndof=");
    p = put_uint(p, (unsigned long)m->ndof);
    p = put_str(p, " nmax=");
    p = put_uint(p, (unsigned long)ARMCTL_NMAX);
    p = put_str(p, " target=" TARGET_NAME "\n");
    *p = '\0';
    OUT(line);

    for (int k = 0; k < 3; k++) {
        double q[N], dq[N];
        state(m, k, q, dq);
        put_array("q", k, q, m->ndof);
        dynamics(m, k, q, dq);
    }
    controllers(m);
    path();

    p = put_str(line, "E armctl-embedded-check ");
    p = put_uint(p, (unsigned long)n_arrays);
    p = put_str(p, fails ? " FAILED\n" : "\n");
    *p = '\0';
    OUT(line);
    return fails != 0;
}
