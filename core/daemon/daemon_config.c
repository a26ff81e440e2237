/* daemon_config: armctld's defaults, one setter per option, and the config
 * file. The command line and the file go through the same setter
 * (armctld_config_set), so an option means the same and is checked the
 * same in both places; a bad value is an error naming the option and the
 * value, never silently clamped. The file is GLib's key-file format
 * (GKeyFile; glib is linked through LCM anyway), group [armctld], keys named
 * as the long options (examples: core/daemon/examples/). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>

#include "daemon.h"

void armctld_config_default(armctld_config *c)
{
    memset(c, 0, sizeof *c);
    c->controller = ARMCTLD_OSC;
    c->rate_hz = 1000;
    /* Gains that reach: a UR5 or Jaco2 gets to a 0.3 m target within 1 mm
     * in well under 3 s of simulated time (tests/daemon). abr_control's
     * kp = 1 stays the Python API's default, not the daemon's. */
    c->kp = 100;
    c->ko = 100;
    c->kv = 20;
    c->ki = 0;
    c->null_damping_kv = 10;
    c->joint_kp = 100;
    c->joint_kv = 20;
    /* abr_control's kd, applied inertia-weighted (daemon_ctrl.c: a scalar kd
     * on a UR5 at a 1 ms step is unstable or does not reach); lambda 5, not
     * abr_control's 30, which sends a 0.3 m step target at up to 3.9 m/s
     * (UR5; 1.2 m/s at 5, still reached in 1.2 s, measured) */
    c->sliding_kd = 160;
    c->sliding_lambda = 5;
    c->sliding_inertia = 1;
    /* abr_control's AvoidObstacles threshold and maximum; gain 20 as
     * test_closedloop2 (abr's 1 barely bends a UR5 reach at kp 100) */
    c->obst_threshold = 0.2;
    c->obst_gain = 20;
    c->obst_max = 500;
    c->joint_limits_tau = 10;
    for (int i = 0; i < 6; i++)
        c->ctrlr_dof[i] = 1;
    c->tau_rate_max = 20000;
    c->stale_ms = 50;
    c->recovery_ticks = 100;
    c->ramp_ticks = 200;
    c->limit_margin = 0.05;
    c->duration = -1;
}

static int num(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    while (*end == ' ')
        end++;
    return !(errno || end == s || *end || !isfinite(*v));
}

static int integer(const char *s, long lo, long hi, int *v)
{
    char *end;
    long x;
    errno = 0;
    x = strtol(s, &end, 10);
    if (errno || end == s || *end || x < lo || x > hi)
        return 0;
    *v = (int)x;
    return 1;
}

/* Comma- or space-separated finite numbers into out (cap); count or -1. */
static int list(const char *s, double *out, int cap)
{
    char buf[1024];
    char *save = NULL, *tok;
    int n = 0;
    if (strlen(s) >= sizeof buf)
        return -1;
    strcpy(buf, s);
    for (tok = strtok_r(buf, ", ;", &save); tok; tok = strtok_r(NULL, ", ;", &save)) {
        if (n == cap || !num(tok, &out[n]))
            return -1;
        n++;
    }
    return n;
}

#define FAIL(...) do { snprintf(err, errlen, __VA_ARGS__); return ARMCTL_EINVAL; } while (0)

int armctld_config_is_flag(const char *name)
{
    return !strcmp(name, "quiet") || !strcmp(name, "mlock") || !strcmp(name, "joint-limits") ||
           !strcmp(name, "joint-limits-gradient") || !strcmp(name, "obstacles-in-null-space");
}

/* A non-negative finite gain. */
static int gain(const char *name, const char *v, double *out, char *err, size_t errlen)
{
    double x;
    if (!num(v, &x) || x < 0)
        FAIL("--%s: '%s' is not a finite number >= 0", name, v);
    *out = x;
    return ARMCTL_OK;
}

int armctld_config_set(armctld_config *c, const char *name, const char *v, char *err, size_t errlen)
{
    double x;
    if (armctld_config_is_flag(name)) {
        int on = 1;
        if (v && !(!strcmp(v, "true") || !strcmp(v, "1"))) {
            if (!strcmp(v, "false") || !strcmp(v, "0"))
                on = 0;
            else
                FAIL("--%s: '%s' is not true/false", name, v);
        }
        if (!strcmp(name, "quiet"))
            c->quiet = on;
        else if (!strcmp(name, "mlock"))
            c->mlock = on;
        else if (!strcmp(name, "joint-limits"))
            c->joint_limits = on;
        else if (!strcmp(name, "joint-limits-gradient"))
            c->joint_limits_gradient = on;
        else
            c->obst_null = on;
        return ARMCTL_OK;
    }
    if (!v)
        FAIL("--%s needs a value (see --help)", name);
    if (!strcmp(name, "arm")) {
        if (!*v || strlen(v) >= sizeof c->arm)
            FAIL("--arm: '%s' is empty or too long", v);
        strcpy(c->arm, v);
    } else if (!strcmp(name, "controller")) {
        if (!strcmp(v, "osc"))
            c->controller = ARMCTLD_OSC;
        else if (!strcmp(v, "joint"))
            c->controller = ARMCTLD_JOINT;
        else if (!strcmp(v, "floating"))
            c->controller = ARMCTLD_FLOATING;
        else if (!strcmp(v, "sliding"))
            c->controller = ARMCTLD_SLIDING;
        else
            FAIL("--controller must be osc, joint, sliding or floating, not '%s'", v);
    } else if (!strcmp(name, "prefix")) {
        size_t k, len = strlen(v);
        if (len == 0 || len >= sizeof c->prefix)
            FAIL("--prefix: '%s' must have 1..%d characters", v, (int)sizeof c->prefix - 1);
        for (k = 0; k < len; k++)
            if (!((v[k] >= 'A' && v[k] <= 'Z') || (v[k] >= 'a' && v[k] <= 'z') ||
                  (v[k] >= '0' && v[k] <= '9') || v[k] == '_' || v[k] == '-'))
                FAIL("--prefix: '%s' may only hold letters, digits, '_' and '-'", v);
        strcpy(c->prefix, v);
    } else if (!strcmp(name, "clock")) {
        if (!strcmp(v, "realtime"))
            c->lockstep = 0;
        else if (!strcmp(v, "lockstep"))
            c->lockstep = 1;
        else
            FAIL("--clock must be realtime or lockstep, not '%s'", v);
    } else if (!strcmp(name, "rate")) {
        if (!num(v, &x) || x < 1 || x > 20000)
            FAIL("--rate: '%s' is not a rate in [1, 20000] Hz", v);
        c->rate_hz = x;
    } else if (!strcmp(name, "lcm-url")) {
        if (strlen(v) >= sizeof c->lcm_url)
            FAIL("--lcm-url: too long");
        strcpy(c->lcm_url, v);
    } else if (!strcmp(name, "key")) {
        if (!*v || strlen(v) >= sizeof c->key_file)
            FAIL("--key: '%s' is empty or too long", v);
        strcpy(c->key_file, v);
    } else if (!strcmp(name, "kp")) {
        return gain(name, v, &c->kp, err, errlen);
    } else if (!strcmp(name, "ko")) {
        return gain(name, v, &c->ko, err, errlen);
    } else if (!strcmp(name, "kv")) {
        return gain(name, v, &c->kv, err, errlen);
    } else if (!strcmp(name, "ki")) {
        return gain(name, v, &c->ki, err, errlen);
    } else if (!strcmp(name, "vmax")) {
        double w[2];
        if (!strcmp(v, "off")) {
            c->use_vmax = 0;
            return ARMCTL_OK;
        }
        if (list(v, w, 2) != 2 || !(w[0] > 0) || !(w[1] > 0))
            FAIL("--vmax: '%s' is not 'off' or two speeds > 0 (m/s,rad/s)", v);
        c->use_vmax = 1;
        c->vmax[0] = w[0];
        c->vmax[1] = w[1];
    } else if (!strcmp(name, "null-damping-kv")) {
        return gain(name, v, &c->null_damping_kv, err, errlen);
    } else if (!strcmp(name, "null-rest-kp")) {
        return gain(name, v, &c->null_rest_kp, err, errlen);
    } else if (!strcmp(name, "null-rest-kv")) {
        return gain(name, v, &c->null_rest_kv, err, errlen);
    } else if (!strcmp(name, "rest-q")) {
        double q[ARMCTL_NMAX];
        int n = list(v, q, ARMCTL_NMAX);
        if (n < 1)
            FAIL("--rest-q: '%s' is not 1..%d finite angles (rad)", v, ARMCTL_NMAX);
        c->rest_set = 1;
        c->rest_n = n;
        for (int i = 0; i < n; i++) {
            c->rest_q[i] = q[i];
            c->rest_mask[i] = 1;
        }
    } else if (!strcmp(name, "rest-mask")) {
        double q[ARMCTL_NMAX];
        int n = list(v, q, ARMCTL_NMAX);
        if (!c->rest_set || n != c->rest_n)
            FAIL("--rest-mask: '%s' needs --rest-q first and one 0/1 per joint of it", v);
        for (int i = 0; i < n; i++) {
            if (q[i] != 0 && q[i] != 1)
                FAIL("--rest-mask: '%s' holds a value other than 0 or 1", v);
            c->rest_mask[i] = (int)q[i];
        }
    } else if (!strcmp(name, "joint-kp")) {
        return gain(name, v, &c->joint_kp, err, errlen);
    } else if (!strcmp(name, "joint-kv")) {
        return gain(name, v, &c->joint_kv, err, errlen);
    } else if (!strcmp(name, "sliding-kd")) {
        return gain(name, v, &c->sliding_kd, err, errlen);
    } else if (!strcmp(name, "sliding-lambda")) {
        return gain(name, v, &c->sliding_lambda, err, errlen);
    } else if (!strcmp(name, "sliding-damping")) {
        if (!strcmp(v, "inertia"))
            c->sliding_inertia = 1;
        else if (!strcmp(v, "scalar"))
            c->sliding_inertia = 0;
        else
            FAIL("--sliding-damping must be inertia or scalar, not '%s'", v);
    } else if (!strcmp(name, "obstacle-threshold")) {
        if (!num(v, &x) || !(x > 0))
            FAIL("--obstacle-threshold: '%s' is not a distance > 0 (m)", v);
        c->obst_threshold = x;
    } else if (!strcmp(name, "obstacle-gain")) {
        return gain(name, v, &c->obst_gain, err, errlen);
    } else if (!strcmp(name, "obstacle-max")) {
        return gain(name, v, &c->obst_max, err, errlen);
    } else if (!strcmp(name, "joint-limits-tau")) {
        return gain(name, v, &c->joint_limits_tau, err, errlen);
    } else if (!strcmp(name, "ctrlr-dof")) {
        static const char axes[] = "xyzabg";
        int dof[6] = {0, 0, 0, 0, 0, 0}, any = 0;
        for (const char *p = v; *p; p++) {
            const char *a = strchr(axes, *p);
            if (!a || dof[a - axes])
                FAIL("--ctrlr-dof: '%s' is not a set of distinct letters of xyzabg", v);
            dof[a - axes] = any = 1;
        }
        if (!any)
            FAIL("--ctrlr-dof: empty");
        memcpy(c->ctrlr_dof, dof, sizeof dof);
    } else if (!strcmp(name, "tau-max")) {
        double t[ARMCTL_NMAX];
        int n = list(v, t, ARMCTL_NMAX);
        if (n < 1)
            FAIL("--tau-max: '%s' is not one or ndof torques > 0 (N.m)", v);
        for (int i = 0; i < n; i++)
            if (!(t[i] > 0))
                FAIL("--tau-max: '%s' holds a torque that is not > 0", v);
        c->tau_max_n = n;
        memcpy(c->tau_max, t, sizeof(double) * (size_t)n);
    } else if (!strcmp(name, "tau-rate-max")) {
        if (!num(v, &x) || !(x > 0))
            FAIL("--tau-rate-max: '%s' is not a rate > 0 (N.m/s)", v);
        c->tau_rate_max = x;
    } else if (!strcmp(name, "stale-ms")) {
        if (!num(v, &x) || x < 1 || x > 60000)
            FAIL("--stale-ms: '%s' is not in [1, 60000] ms", v);
        c->stale_ms = x;
        c->stale_set = 1;
    } else if (!strcmp(name, "recovery-ticks")) {
        if (!integer(v, 1, 1000000, &c->recovery_ticks))
            FAIL("--recovery-ticks: '%s' is not an integer in [1, 1000000]", v);
    } else if (!strcmp(name, "ramp-ticks")) {
        if (!integer(v, 0, 1000000, &c->ramp_ticks))
            FAIL("--ramp-ticks: '%s' is not an integer in [0, 1000000]", v);
    } else if (!strcmp(name, "limit-margin")) {
        if (!num(v, &x) || x < 0)
            FAIL("--limit-margin: '%s' is not a finite number >= 0 (rad)", v);
        c->limit_margin = x;
    } else if (!strcmp(name, "max-overruns")) {
        if (!integer(v, 0, 1000000, &c->max_overruns))
            FAIL("--max-overruns: '%s' is not an integer in [0, 1000000]", v);
    } else if (!strcmp(name, "sched-fifo")) {
        if (!integer(v, 0, 99, &c->sched_fifo))
            FAIL("--sched-fifo: '%s' is not a priority in [0, 99]", v);
    } else if (!strcmp(name, "jitter-histogram")) {
        if (!*v || strlen(v) >= sizeof c->jitter_file)
            FAIL("--jitter-histogram: '%s' is empty or too long", v);
        strcpy(c->jitter_file, v);
    } else if (!strcmp(name, "duration")) {
        if (!num(v, &x) || !(x > 0))
            FAIL("--duration: '%s' is not a time > 0 (s)", v);
        c->duration = x;
    } else {
        FAIL("unknown option '--%s' (see --help)", name);
    }
    return ARMCTL_OK;
}

int armctld_config_load(armctld_config *c, const char *path, char *err, size_t errlen)
{
    GKeyFile *kf = g_key_file_new();
    GError *ge = NULL;
    gchar **keys = NULL;
    gsize nkeys = 0;
    int rc = ARMCTL_OK;
    if (!g_key_file_load_from_file(kf, path, G_KEY_FILE_NONE, &ge)) {
        snprintf(err, errlen, "--config %s: %s", path, ge ? ge->message : "cannot read");
        rc = ARMCTL_EIO;
        goto out;
    }
    {
        /* Only [armctld]: a misspelt group would otherwise be ignored silently. */
        gsize ng = 0;
        gchar **groups = g_key_file_get_groups(kf, &ng);
        for (gsize i = 0; i < ng && rc == ARMCTL_OK; i++)
            if (strcmp(groups[i], "armctld")) {
                snprintf(err, errlen, "--config %s: unknown group [%s] (only [armctld])", path,
                         groups[i]);
                rc = ARMCTL_EINVAL;
            }
        g_strfreev(groups);
        if (rc)
            goto out;
    }
    keys = g_key_file_get_keys(kf, "armctld", &nkeys, NULL);
    for (gsize i = 0; keys && i < nkeys; i++) {
        char sub[ARMCTLD_ERRLEN];
        gchar *v;
        if (!strcmp(keys[i], "config")) {
            snprintf(err, errlen, "--config %s: a config file cannot include another", path);
            rc = ARMCTL_EINVAL;
            break;
        }
        v = g_key_file_get_string(kf, "armctld", keys[i], NULL);
        rc = armctld_config_set(c, keys[i], v, sub, sizeof sub);
        if (rc)
            snprintf(err, errlen, "--config %s: key %s: %s", path, keys[i], sub);
        g_free(v);
        if (rc)
            break;
    }
out:
    if (ge)
        g_error_free(ge);
    g_strfreev(keys);
    g_key_file_free(kf);
    return rc;
}
