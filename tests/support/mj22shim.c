/* mj22shim: a tiny C shim so Python (ctypes) can read MuJoCo 2.2's mjModel
 * and mjData fields by name without hard-coding struct offsets.
 *
 * Struct layouts change between MuJoCo versions; the X-macros in
 * <mujoco/mjxmacro.h> are MuJoCo's own list of every array field with its
 * element type and shape, so the offsets come from the compiler that sees the
 * real headers. Trade-off: test-only code, it copies nothing itself (Python
 * copies from the returned pointer) and it keeps one static buffer for the
 * warnings MuJoCo reports through mju_user_warning while a model loads, so it
 * is not thread-safe; the tests load models from one thread.
 *
 * Built by tests/support/module.mk into $(BUILD)/tests/support/libmj22shim.so,
 * or compiled on the fly by tests/support/mj22.py.
 */
#include <string.h>
#include <stdio.h>
#include <mujoco/mujoco.h>
#include <mujoco/mjxmacro.h>

/* Element kinds reported by mj22_field. */
enum { MJ22_MJTNUM = 0, MJ22_INT = 1, MJ22_FLOAT = 2, MJ22_BYTE = 3, MJ22_CHAR = 4, MJ22_OTHER = 5 };

static char warn_buf[4096]; /* warnings captured during the last mj22_load */

static int kind_of(const char *type)
{
    if (strcmp(type, "mjtNum") == 0) return MJ22_MJTNUM;
    if (strcmp(type, "int") == 0) return MJ22_INT;
    if (strcmp(type, "float") == 0) return MJ22_FLOAT;
    if (strcmp(type, "mjtByte") == 0) return MJ22_BYTE;
    if (strcmp(type, "char") == 0) return MJ22_CHAR;
    return MJ22_OTHER;
}

static void capture_warning(const char *msg)
{
    size_t used = strlen(warn_buf);
    if (used + 2 < sizeof warn_buf) {
        snprintf(warn_buf + used, sizeof warn_buf - used, "%s\n", msg);
    }
}

/* Load an MJCF file; returns the mjModel or NULL with err filled. Compiler
 * warnings raised while loading are kept for mj22_last_warnings. */
void *mj22_load(const char *path, char *err, int errlen)
{
    void (*old)(const char *) = mju_user_warning;
    mjModel *m;
    warn_buf[0] = '\0';
    mju_user_warning = capture_warning;
    m = mj_loadXML(path, NULL, err, errlen);
    mju_user_warning = old;
    return m;
}

/* Text of the warnings captured by the last mj22_load ("" if none). */
const char *mj22_last_warnings(void)
{
    return warn_buf;
}

/* Value of an int size field of mjModel (nq, nv, nbody, ...); -1 if unknown. */
int mj22_size(const mjModel *m, const char *name)
{
#define X(n) if (strcmp(name, #n) == 0) return m->n;
    MJMODEL_INTS
#undef X
    return -1;
}

/* Address, element kind and shape (nr x nc) of the array field `name` of
 * mjModel (if d is NULL or the name is a model field) or mjData.
 * Returns 0, or -1 if there is no such field. */
int mj22_field(const mjModel *m, const mjData *d, const char *name,
               int *kind, int *nr, int *nc, void **ptr)
{
    {
        MJMODEL_POINTERS_PREAMBLE(m)
#define X(type, fname, r, c)                                   \
        if (strcmp(name, #fname) == 0) {                       \
            *kind = kind_of(#type); *nr = m->r; *nc = (c);     \
            *ptr = (void *)m->fname; return 0;                 \
        }
        MJMODEL_POINTERS
#undef X
        (void)nuser_body; (void)nuser_jnt; (void)nuser_geom; (void)nuser_site;
        (void)nuser_cam; (void)nuser_tendon; (void)nuser_actuator;
        (void)nuser_sensor; (void)nq; (void)nv; (void)na; (void)nu; (void)nmocap;
    }
    if (d) {
        MJDATA_POINTERS_PREAMBLE(m)
#define X(type, fname, r, c)                                   \
        if (strcmp(name, #fname) == 0) {                       \
            *kind = kind_of(#type); *nr = m->r; *nc = (c);     \
            *ptr = (void *)d->fname; return 0;                 \
        }
        MJDATA_POINTERS
#undef X
        (void)nv; (void)njmax;
        if (strcmp(name, "ncon") == 0) {
            *kind = MJ22_INT; *nr = 1; *nc = 1; *ptr = (void *)&d->ncon; return 0;
        }
    }
    if (strcmp(name, "opt_gravity") == 0) {
        *kind = MJ22_MJTNUM; *nr = 1; *nc = 3; *ptr = (void *)m->opt.gravity; return 0;
    }
    if (strcmp(name, "opt_timestep") == 0) {
        *kind = MJ22_MJTNUM; *nr = 1; *nc = 1; *ptr = (void *)&m->opt.timestep; return 0;
    }
    return -1;
}

/* Number of times MuJoCo raised warning `i` (mjtWarning) on d; -1 if i is bad. */
int mj22_warning_count(const mjData *d, int i)
{
    if (i < 0 || i >= mjNWARNING) return -1;
    return d->warning[i].number;
}

/* Geom ids of contact k (0 <= k < ncon) into g[2]; returns 0 or -1. */
int mj22_contact_geoms(const mjData *d, int k, int g[2])
{
    if (k < 0 || k >= d->ncon) return -1;
    g[0] = d->contact[k].geom1;
    g[1] = d->contact[k].geom2;
    return 0;
}
