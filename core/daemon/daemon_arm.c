/* daemon_arm: find the arm's generated code, dlopen it and check the
 * descriptor before anything calls through it.
 *
 * Three spellings of --arm:
 *   NAME         a shipped arm, $ARMCTL_BUILD/arms/NAME/libNAME.so (else the
 *                build tree armctld was built from), kept current by make;
 *   libNAME.so   a generated arm library given by path;
 *   MODEL_FILE   any model file codegen reads: generated once through
 *                armctl.arms (its content-keyed cache, atomic, shared with
 *                the Python tools), so the daemon never runs a second copy of
 *                the generator's rules; then loaded like libNAME.so.
 * dlopen rather than linking every arm in: one binary serves every arm,
 * including ones the daemon was not built with. The descriptor symbol is
 * NAME_model (codegen's convention). */
#define _XOPEN_SOURCE 700   /* realpath */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "daemon.h"

#ifndef ARMCTLD_BUILD_DIR
#define ARMCTLD_BUILD_DIR "build"
#endif
#ifndef ARMCTLD_REPO
#define ARMCTLD_REPO "."
#endif
#ifndef ARMCTLD_PYTHON
#define ARMCTLD_PYTHON ".venv/bin/python"
#endif

static int ends_with(const char *s, const char *tail)
{
    size_t a = strlen(s), b = strlen(tail);
    return a >= b && !strcmp(s + a - b, tail);
}

/* Write the message into err and return: EINVAL for a bad descriptor, EIO for
 * an arm that cannot be found, generated or loaded. */
#define EFAIL(...) do { snprintf(err, errlen, __VA_ARGS__); return ARMCTL_EINVAL; } while (0)
#define IOFAIL(...) do { snprintf(err, errlen, __VA_ARGS__); return ARMCTL_EIO; } while (0)

int armctld_arm_check(const armctl_model *m, char *err, size_t errlen)
{
    /* ABI: when model.h gains abi_version / struct_size as its first fields,
     * this is the one line to add here:
     *   if (m->abi_version != ARMCTL_MODEL_ABI_VERSION || m->struct_size != sizeof *m) EFAIL(...); */
    if (!m->name || !m->source || !m->source_hash)
        EFAIL("descriptor without name, source or source_hash");
    if (m->ndof < 1 || m->ndof > ARMCTL_NMAX)
        EFAIL("descriptor of %s: ndof %d outside 1..%d", m->name, m->ndof, ARMCTL_NMAX);
    if (m->nframes < 1 || m->nframes > 100000 || m->ee_frame < 0 || m->ee_frame >= m->nframes)
        EFAIL("descriptor of %s: nframes %d / ee_frame %d inconsistent", m->name, m->nframes,
              m->ee_frame);
    if (!m->frame_names || !m->frame_kinds || !m->joint_names || !m->joint_types ||
        !m->joint_limited || !m->q_min || !m->q_max || !m->tau_max || !m->q_rest ||
        !m->armature || !m->damping)
        EFAIL("descriptor of %s: a table is missing", m->name);
    if (!m->T || !m->J || !m->M || !m->g || !m->Cdq || !m->osc_terms)
        EFAIL("descriptor of %s: a function is missing", m->name);
    for (int f = 0; f < m->nframes; f++)
        if (!m->frame_names[f])
            EFAIL("descriptor of %s: frame %d has no name", m->name, f);
    for (int i = 0; i < m->ndof; i++) {
        if (!m->joint_names[i])
            EFAIL("descriptor of %s: joint %d has no name", m->name, i);
        if (!(m->tau_max[i] > 0) || m->tau_max[i] > 1e9)
            EFAIL("descriptor of %s: tau_max of joint %s is not a positive finite limit", m->name,
                  m->joint_names[i]);
        if (m->joint_limited[i] && !(m->q_min[i] < m->q_max[i]))
            EFAIL("descriptor of %s: joint %s has q_min >= q_max", m->name, m->joint_names[i]);
    }
    if (strlen(m->source_hash) != 64 || strspn(m->source_hash, "0123456789abcdef") != 64)
        EFAIL("descriptor of %s: source_hash '%s' is not a sha256", m->name, m->source_hash);
    return ARMCTL_OK;
}

/* dlopen so and read NAME_model. */
static int open_so(armctld_arm *a, const char *so, const char *name, char *err, size_t errlen)
{
    char sym[160];
    if (strlen(so) >= sizeof a->so_path || strlen(name) >= sizeof a->name)
        IOFAIL("arm path or name too long: %s", so);
    strcpy(a->so_path, so);
    strcpy(a->name, name);
    a->dl = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!a->dl) {
        snprintf(err, errlen, "cannot load %s: %s", so, dlerror());
        return ARMCTL_EIO;
    }
    snprintf(sym, sizeof sym, "%s_model", name);
    a->m = (const armctl_model *)dlsym(a->dl, sym);
    if (!a->m) {
        snprintf(err, errlen, "%s has no descriptor %s (not a generated arm?)", so, sym);
        return ARMCTL_EIO;
    }
    if (strcmp(a->m->name ? a->m->name : "", name)) {
        snprintf(err, errlen, "%s: descriptor %s names arm '%s'", so, sym, a->m->name ? a->m->name : "");
        return ARMCTL_EINVAL;
    }
    return armctld_arm_check(a->m, err, errlen);
}

/* Generate a model file through armctl.arms (cached) and report the .so. */
static int codegen_model(armctld_arm *a, const char *file, char *err, size_t errlen)
{
    char abs[1024], cmd[2048], line[2048];
    const char *py = getenv("ARMCTL_PYTHON") ? getenv("ARMCTL_PYTHON") : ARMCTLD_PYTHON;
    FILE *p;
    char *tab;
    int st;
    if (!realpath(file, abs))
        IOFAIL("cannot resolve model file %s", file);
    /* paths reach Python through the environment, never through the shell */
    setenv("ARMCTLD_MODEL_FILE", abs, 1);
    snprintf(cmd, sizeof cmd,
             "PYTHONPATH='%s/tools:%s' '%s' -c 'import os; from armctl import arms; "
             "a = arms.load(os.environ[\"ARMCTLD_MODEL_FILE\"]); print(a._lib._name + \"\\t\" + a.name)'",
             ARMCTLD_REPO, ARMCTLD_REPO, py);
    fflush(NULL);
    p = popen(cmd, "r");
    if (!p)
        IOFAIL("cannot run %s for %s", py, file);
    line[0] = '\0';
    if (!fgets(line, sizeof line, p))
        line[0] = '\0';
    st = pclose(p);
    unsetenv("ARMCTLD_MODEL_FILE");
    line[strcspn(line, "\n")] = '\0';
    tab = strchr(line, '\t');
    if (st != 0 || !tab) {
        snprintf(err, errlen, "generating %s through armctl.arms failed (its message is above)", file);
        return ARMCTL_EIO;
    }
    *tab = '\0';
    return open_so(a, line, tab + 1, err, errlen);
}

int armctld_arm_load(armctld_arm *a, const char *spec, char *err, size_t errlen)
{
    memset(a, 0, sizeof *a);
    if (ends_with(spec, ".so")) {
        /* libNAME.so: NAME from the file name */
        const char *b = strrchr(spec, '/');
        char name[128], abs[1024];
        size_t len;
        b = b ? b + 1 : spec;
        if (strncmp(b, "lib", 3))
            IOFAIL("--arm %s: an arm library is named libNAME.so", spec);
        len = strlen(b) - 6;
        if (len == 0 || len >= sizeof name)
            IOFAIL("--arm %s: bad library name", spec);
        memcpy(name, b + 3, len);
        name[len] = '\0';
        /* an absolute path: dlopen would search the library path for a bare name */
        if (!realpath(spec, abs))
            IOFAIL("--arm %s: no such file", spec);
        return open_so(a, abs, name, err, errlen);
    }
    if (strchr(spec, '/') || access(spec, F_OK) == 0) {
        if (access(spec, R_OK))
            IOFAIL("--arm %s: cannot read the model file", spec);
        return codegen_model(a, spec, err, errlen);
    }
    if (strspn(spec, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != strlen(spec))
        IOFAIL("--arm %s: not an arm name, a model file or a libNAME.so", spec);
    {
        char so[1024];
        const char *b = getenv("ARMCTL_BUILD");
        if (b && *b) {
            snprintf(so, sizeof so, "%s/arms/%s/lib%s.so", b, spec, spec);
            if (access(so, R_OK) == 0)
                return open_so(a, so, spec, err, errlen);
        }
        snprintf(so, sizeof so, "%s/arms/%s/lib%s.so", ARMCTLD_BUILD_DIR, spec, spec);
        if (access(so, R_OK) == 0)
            return open_so(a, so, spec, err, errlen);
        snprintf(err, errlen, "--arm %s: no shipped arm of that name (no %s; run make) and no such file",
                 spec, so);
        return ARMCTL_EIO;
    }
}

void armctld_arm_close(armctld_arm *a)
{
    if (a->dl)
        dlclose(a->dl);
    memset(a, 0, sizeof *a);
}
