/* armctl_rot: quaternions, rotation matrices and the 24 Euler axis codes.
 *
 * Conventions follow abr_control / Gohlke's transformations.py so that ported
 * user code gives the same numbers: Euler codes are decoded into Shoemake's
 * (first axis, parity, repetition, frame) tuple, and the gimbal-lock branch
 * uses the same 4*eps threshold. Where transformations.py is numerically
 * weak we deliberately differ: matrix -> quaternion uses Shepperd's method
 * (branch on the largest of trace and diagonal) rather than an eigenvector
 * solve, so it is exact for rotation matrices and costs a few flops; the
 * result is only a best fit for non-orthonormal input. Euler -> quaternion
 * returns w >= 0 (transformations.py may return -q, the same rotation). */
#include "armctl/rot.h"
#include "armctl/la.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

/* Gimbal-lock threshold of transformations.py (_EPS = 4 * machine epsilon). */
#define ROT_EPS (4.0 * DBL_EPSILON)

typedef struct rot_axes {
    const char *name;
    unsigned char first;  /* first axis 0=x 1=y 2=z (of the static-frame form) */
    unsigned char parity; /* 1 if the axis sequence is odd (e.g. x z y) */
    unsigned char repeat; /* 1 if first and last axes are the same (e.g. z y z) */
    unsigned char frame;  /* 1 = rotating axes ('r'), handled as reversed static */
} rot_axes;

/* Id = index in this table = position in ARMCTL_ROT_AXES_LIST. */
#define AXES_ROW(code, first, parity, repeat, frame) {#code, first, parity, repeat, frame},
static const rot_axes AXES[] = { ARMCTL_ROT_AXES_LIST(AXES_ROW) };
#undef AXES_ROW
/* C99 static assert: rot.h's ARMCTL_ROT_NAXES counts the list. */
typedef char rot_naxes_matches_list[sizeof AXES / sizeof AXES[0] == ARMCTL_ROT_NAXES ? 1 : -1];

/* Cyclic successor of an axis, indexed by axis + parity (or - parity + 1). */
static const int NEXT_AXIS[4] = {1, 2, 0, 1};

static int is_unit(const double q[4])
{
    const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    return fabs(n2 - 1.0) <= ROT_EPS;
}

/* i, j, k: the axes in the order the code applies them (static form). */
static void axes_ijk(const rot_axes *a, int *i, int *j, int *k)
{
    *i = a->first;
    *j = NEXT_AXIS[*i + a->parity];
    *k = NEXT_AXIS[*i - a->parity + 1];
}

double armctl_rot_wrap_angle(double a)
{
    if (a >= -ARMCTL_PI && a < ARMCTL_PI)
        return a;   /* no round trip through a + pi, so in-range angles stay exact */
    double w = fmod(a + ARMCTL_PI, 2.0 * ARMCTL_PI);   /* in (-2pi, 2pi), NaN for Inf */
    if (w < 0.0)
        w += 2.0 * ARMCTL_PI;
    w -= ARMCTL_PI;
    if (w >= ARMCTL_PI)   /* w + 2pi rounded up to 2pi: a sat just below an odd multiple of pi */
        w = -ARMCTL_PI;
    assert(isnan(w) || (w >= -ARMCTL_PI && w < ARMCTL_PI));
    return w;
}

void armctl_rot_quat_mul(const double a[4], const double b[4], double out[4])
{
    assert(a && b && out);
    const double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    const double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    const double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    const double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    out[0] = w; out[1] = x; out[2] = y; out[3] = z;
}

void armctl_rot_quat_conj(const double q[4], double out[4])
{
    assert(q && out);
    out[0] = q[0]; out[1] = -q[1]; out[2] = -q[2]; out[3] = -q[3];
}

int armctl_rot_quat_normalize(const double q[4], double out[4])
{
    assert(q && out);
    if (!armctl_la_all_finite(q, 4))
        return ARMCTL_ENONFINITE;
    /* hypot-style scaling keeps tiny and huge quaternions from under/overflowing */
    double m = 0.0;
    for (int i = 0; i < 4; i++)
        if (fabs(q[i]) > m)
            m = fabs(q[i]);
    if (m == 0.0)
        return ARMCTL_EINVAL;
    double s = 0.0, t[4];
    for (int i = 0; i < 4; i++) {
        t[i] = q[i] / m;
        s += t[i] * t[i];
    }
    const double n = sqrt(s);
    for (int i = 0; i < 4; i++)
        out[i] = t[i] / n;
    return ARMCTL_OK;
}

void armctl_rot_quat_to_mat(const double q[4], double R[9])
{
    assert(q && R);
    double u[4] = { q[0], q[1], q[2], q[3] };
    double n2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] + u[3] * u[3];
    if (!(n2 > DBL_MIN && n2 < DBL_MAX)) {
        /* |q|^2 under- or overflowed (or q is zero, NaN or Inf): normalise with
         * scaling first, so a tiny or huge q still gives its rotation */
        const int rc = armctl_rot_quat_normalize(q, u);
        if (rc) { /* zero: identity, as Gohlke does for n < eps; NaN/Inf: all NaN */
            for (int i = 0; i < 9; i++)
                R[i] = rc == ARMCTL_EINVAL ? ((i % 4 == 0) ? 1.0 : 0.0) : NAN;
            return;
        }
        n2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] + u[3] * u[3];
    }
    const double s = 2.0 / n2; /* folds the normalisation into the products */
    const double w = u[0], x = u[1], y = u[2], z = u[3];
    const double xx = s * x * x, yy = s * y * y, zz = s * z * z;
    const double xy = s * x * y, xz = s * x * z, yz = s * y * z;
    const double wx = s * w * x, wy = s * w * y, wz = s * w * z;
    R[0] = 1.0 - yy - zz; R[1] = xy - wz;       R[2] = xz + wy;
    R[3] = xy + wz;       R[4] = 1.0 - xx - zz; R[5] = yz - wx;
    R[6] = xz - wy;       R[7] = yz + wx;       R[8] = 1.0 - xx - yy;
}

int armctl_rot_mat_to_quat(const double R[9], double q[4])
{
    assert(R && q);
    if (!armctl_la_all_finite(R, 9))
        return ARMCTL_ENONFINITE;
    const double tr = R[0] + R[4] + R[8];
    double t[4];
    /* Pick the largest of 4w^2-1 (= trace), 4x^2-1 ... so the divisor is >= 1/2. */
    if (tr >= R[0] && tr >= R[4] && tr >= R[8]) {
        const double r = sqrt(1.0 + tr); /* = 2|w| */
        t[0] = 0.5 * r;
        t[1] = (R[7] - R[5]) * 0.5 / r;
        t[2] = (R[2] - R[6]) * 0.5 / r;
        t[3] = (R[3] - R[1]) * 0.5 / r;
    } else if (R[0] >= R[4] && R[0] >= R[8]) {
        const double r = sqrt(fmax(0.0, 1.0 + R[0] - R[4] - R[8])); /* = 2|x| */
        t[1] = 0.5 * r;
        t[0] = (R[7] - R[5]) * 0.5 / r;
        t[2] = (R[1] + R[3]) * 0.5 / r;
        t[3] = (R[2] + R[6]) * 0.5 / r;
    } else if (R[4] >= R[8]) {
        const double r = sqrt(fmax(0.0, 1.0 - R[0] + R[4] - R[8])); /* = 2|y| */
        t[2] = 0.5 * r;
        t[0] = (R[2] - R[6]) * 0.5 / r;
        t[1] = (R[1] + R[3]) * 0.5 / r;
        t[3] = (R[5] + R[7]) * 0.5 / r;
    } else {
        const double r = sqrt(fmax(0.0, 1.0 - R[0] - R[4] + R[8])); /* = 2|z| */
        t[3] = 0.5 * r;
        t[0] = (R[3] - R[1]) * 0.5 / r;
        t[1] = (R[2] + R[6]) * 0.5 / r;
        t[2] = (R[5] + R[7]) * 0.5 / r;
    }
    if (t[0] < 0.0)
        for (int i = 0; i < 4; i++)
            t[i] = -t[i];
    /* The chosen component is >= 1/2 for a rotation matrix; for garbage input
     * (e.g. all zeros) normalisation can still fail, which is bad input. */
    return armctl_rot_quat_normalize(t, q) == ARMCTL_OK ? ARMCTL_OK : ARMCTL_EINVAL;
}

int armctl_rot_axes_from_chars(const char *code, size_t len)
{
    if (!code)
        return ARMCTL_EINVAL;
    for (int a = 0; a < ARMCTL_ROT_NAXES; a++)
        /* every name is 4 bytes, so memcmp never reads past code[len - 1], and
         * a NUL inside the len bytes ("rxyz\0junk") never matches */
        if (len == strlen(AXES[a].name) && memcmp(code, AXES[a].name, len) == 0)
            return a;
    return ARMCTL_EINVAL;
}

int armctl_rot_axes_from_string(const char *code)
{
    return code ? armctl_rot_axes_from_chars(code, strlen(code)) : ARMCTL_EINVAL;
}

const char *armctl_rot_axes_name(int axes)
{
    if (axes < 0 || axes >= ARMCTL_ROT_NAXES)
        return NULL;
    return AXES[axes].name;
}

int armctl_rot_euler_to_mat(const double e[3], int axes, double R[9])
{
    assert(e && R);
    if (axes < 0 || axes >= ARMCTL_ROT_NAXES)
        return ARMCTL_EINVAL;
    if (!armctl_la_all_finite(e, 3))
        return ARMCTL_ENONFINITE;
    const rot_axes *a = &AXES[axes];
    int i, j, k;
    axes_ijk(a, &i, &j, &k);
    double ai = e[0], aj = e[1], ak = e[2];
    if (a->frame) { /* rotating axes = static axes applied in reverse order */
        const double t = ai; ai = ak; ak = t;
    }
    if (a->parity) {
        ai = -ai; aj = -aj; ak = -ak;
    }
    const double si = sin(ai), sj = sin(aj), sk = sin(ak);
    const double ci = cos(ai), cj = cos(aj), ck = cos(ak);
    const double cc = ci * ck, cs = ci * sk, sc = si * ck, ss = si * sk;
    double M[3][3];
    if (a->repeat) {
        M[i][i] = cj;       M[i][j] = sj * si;            M[i][k] = sj * ci;
        M[j][i] = sj * sk;  M[j][j] = -cj * ss + cc;      M[j][k] = -cj * cs - sc;
        M[k][i] = -sj * ck; M[k][j] = cj * sc + cs;       M[k][k] = cj * cc - ss;
    } else {
        M[i][i] = cj * ck;  M[i][j] = sj * sc - cs;       M[i][k] = sj * cc + ss;
        M[j][i] = cj * sk;  M[j][j] = sj * ss + cc;       M[j][k] = sj * cs - sc;
        M[k][i] = -sj;      M[k][j] = cj * si;            M[k][k] = cj * ci;
    }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            R[3 * r + c] = M[r][c];
    return ARMCTL_OK;
}

int armctl_rot_mat_to_euler(const double R[9], int axes, double e[3])
{
    assert(R && e);
    if (axes < 0 || axes >= ARMCTL_ROT_NAXES)
        return ARMCTL_EINVAL;
    if (!armctl_la_all_finite(R, 9))
        return ARMCTL_ENONFINITE;
    const rot_axes *a = &AXES[axes];
    int i, j, k;
    axes_ijk(a, &i, &j, &k);
#define M_(r, c) R[3 * (r) + (c)]
    double ax, ay, az;
    if (a->repeat) {
        const double sy = sqrt(M_(i, j) * M_(i, j) + M_(i, k) * M_(i, k));
        if (sy > ROT_EPS) {
            ax = atan2(M_(i, j), M_(i, k));
            ay = atan2(sy, M_(i, i));
            az = atan2(M_(j, i), -M_(k, i));
        } else { /* gimbal lock: first and third axes coincide; put it all in ax */
            ax = atan2(-M_(j, k), M_(j, j));
            ay = atan2(sy, M_(i, i));
            az = 0.0;
        }
    } else {
        const double cy = sqrt(M_(i, i) * M_(i, i) + M_(j, i) * M_(j, i));
        if (cy > ROT_EPS) {
            ax = atan2(M_(k, j), M_(k, k));
            ay = atan2(-M_(k, i), cy);
            az = atan2(M_(j, i), M_(i, i));
        } else { /* gimbal lock: middle angle +-pi/2 */
            ax = atan2(-M_(j, k), M_(j, j));
            ay = atan2(-M_(k, i), cy);
            az = 0.0;
        }
    }
#undef M_
    if (a->parity) {
        ax = -ax; ay = -ay; az = -az;
    }
    if (a->frame) {
        const double t = ax; ax = az; az = t;
    }
    e[0] = ax; e[1] = ay; e[2] = az;
    return ARMCTL_OK;
}

int armctl_rot_euler_to_quat(const double e[3], int axes, double q[4])
{
    assert(e && q);
    if (axes < 0 || axes >= ARMCTL_ROT_NAXES)
        return ARMCTL_EINVAL;
    if (!armctl_la_all_finite(e, 3))
        return ARMCTL_ENONFINITE;
    const rot_axes *a = &AXES[axes];
    /* quaternion component indices (1..3) of the three axes */
    const int i = a->first + 1;
    const int j = NEXT_AXIS[i + a->parity - 1] + 1;
    const int k = NEXT_AXIS[i - a->parity] + 1;
    double ai = e[0], aj = e[1], ak = e[2];
    if (a->frame) {
        const double t = ai; ai = ak; ak = t;
    }
    if (a->parity)
        aj = -aj;
    ai *= 0.5; aj *= 0.5; ak *= 0.5;
    const double ci = cos(ai), si = sin(ai), cj = cos(aj), sj = sin(aj);
    const double ck = cos(ak), sk = sin(ak);
    const double cc = ci * ck, cs = ci * sk, sc = si * ck, ss = si * sk;
    double t[4];
    if (a->repeat) {
        t[0] = cj * (cc - ss);
        t[i] = cj * (cs + sc);
        t[j] = sj * (cc + ss);
        t[k] = sj * (cs - sc);
    } else {
        t[0] = cj * cc + sj * ss;
        t[i] = cj * sc - sj * cs;
        t[j] = cj * ss + sj * cc;
        t[k] = cj * cs - sj * sc;
    }
    if (a->parity)
        t[j] = -t[j];
    if (t[0] < 0.0)
        for (int m = 0; m < 4; m++)
            t[m] = -t[m];
    memcpy(q, t, sizeof t);
    return ARMCTL_OK;
}

int armctl_rot_quat_to_euler(const double q[4], int axes, double e[3])
{
    assert(q && e);
    if (axes < 0 || axes >= ARMCTL_ROT_NAXES)
        return ARMCTL_EINVAL;
    double u[4], R[9];
    const int rc = armctl_rot_quat_normalize(q, u);
    if (rc)
        return rc;
    armctl_rot_quat_to_mat(u, R);
    return armctl_rot_mat_to_euler(R, axes, e);
}

int armctl_rot_slerp(const double q0[4], const double q1[4], double f, double out[4])
{
    assert(q0 && q1 && out);
    if (!isfinite(f))
        return ARMCTL_ENONFINITE;
    if (f < 0.0 || f > 1.0)
        return ARMCTL_EINVAL;
    double a[4], b[4];
    int rc = armctl_rot_quat_normalize(q0, a);
    if (rc)
        return rc;
    rc = armctl_rot_quat_normalize(q1, b);
    if (rc)
        return rc;
    /* The ends return the caller's quaternion bit for bit when it is already
     * unit to working precision (re-normalising could move the last bit). */
    if (f == 0.0) {
        memcpy(out, is_unit(q0) ? q0 : a, sizeof a);
        return ARMCTL_OK;
    }
    if (f == 1.0) {
        memcpy(out, is_unit(q1) ? q1 : b, sizeof b);
        return ARMCTL_OK;
    }
    const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    if (d < 0.0) /* shorter arc: use -q1, the same rotation */
        for (int i = 0; i < 4; i++)
            b[i] = -b[i];
    /* theta from atan2 of |a - b| and |a + b| is accurate at both ends,
     * unlike acos(d) near d = 1, and sin((1-f) theta) / sin(theta) keeps
     * full relative accuracy however small theta is, so only theta = 0 (the
     * same rotation, either sign) needs its own branch: a cut-off on d
     * (1 - |d| < 4 eps, i.e. theta < 8e-8 rad) would return q0 for a
     * resolvable rotation and jump to q1 at f = 1. */
    double dm = 0.0, dp = 0.0;
    for (int i = 0; i < 4; i++) {
        dm += (a[i] - b[i]) * (a[i] - b[i]);
        dp += (a[i] + b[i]) * (a[i] + b[i]);
    }
    const double theta = 2.0 * atan2(sqrt(dm), sqrt(dp));
    if (!(sin(theta) > 0.0)) { /* same rotation: nothing to interpolate */
        memcpy(out, a, sizeof a);
        return ARMCTL_OK;
    }
    const double isin = 1.0 / sin(theta);
    const double w0 = sin((1.0 - f) * theta) * isin;
    const double w1 = sin(f * theta) * isin;
    for (int i = 0; i < 4; i++)
        out[i] = w0 * a[i] + w1 * b[i];
    return ARMCTL_OK;
}

double armctl_rot_quat_angle(const double q0[4], const double q1[4])
{
    assert(q0 && q1);
    double a[4], b[4], c[4], r[4];
    if (armctl_rot_quat_normalize(q0, a) || armctl_rot_quat_normalize(q1, b))
        return NAN;
    armctl_rot_quat_conj(a, c);
    armctl_rot_quat_mul(b, c, r); /* r takes q0 to q1 */
    const double s = sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
    return 2.0 * atan2(s, fabs(r[0]));
}

int armctl_rot_quat_from_axis_angle(const double axis[3], double angle, double q[4])
{
    assert(axis && q);
    if (!armctl_la_all_finite(axis, 3) || !isfinite(angle))
        return ARMCTL_ENONFINITE;
    const double n = armctl_la_norm(axis, 3); /* scaled: a 1e-200 axis is not zero */
    if (n == 0.0) {
        if (angle != 0.0)
            return ARMCTL_EINVAL;
        q[0] = 1.0; q[1] = q[2] = q[3] = 0.0;
        return ARMCTL_OK;
    }
    const double s = sin(0.5 * angle) / n;
    q[0] = cos(0.5 * angle);
    q[1] = s * axis[0]; q[2] = s * axis[1]; q[3] = s * axis[2];
    return ARMCTL_OK;
}

int armctl_rot_quat_from_rotvec(const double v[3], double q[4])
{
    assert(v && q);
    if (!armctl_la_all_finite(v, 3))
        return ARMCTL_ENONFINITE;
    const double t2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const double t = sqrt(t2);
    double s; /* sin(t/2)/t */
    if (t < 1e-4) /* series; next term t^6/645120 is below 1e-28 */
        s = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;
    else
        s = sin(0.5 * t) / t;
    const double w = cos(0.5 * t), x = s * v[0], y = s * v[1], z = s * v[2];
    q[0] = w; q[1] = x; q[2] = y; q[3] = z;
    return ARMCTL_OK;
}

int armctl_rot_quat_to_rotvec(const double q[4], double v[3])
{
    assert(q && v);
    double u[4];
    const int rc = armctl_rot_quat_normalize(q, u);
    if (rc)
        return rc;
    if (u[0] < 0.0)
        for (int i = 0; i < 4; i++)
            u[i] = -u[i];
    const double s = sqrt(u[1] * u[1] + u[2] * u[2] + u[3] * u[3]); /* sin(angle/2) */
    double g; /* angle / s */
    if (s < 1e-6) {
        /* angle/s = 2 atan(s/w)/s = (2/w)(1 - x^2/3 + ...), x = s/w, w ~ 1 */
        const double x2 = (s / u[0]) * (s / u[0]);
        g = 2.0 / u[0] * (1.0 - x2 / 3.0);
    } else {
        g = 2.0 * atan2(s, u[0]) / s;
    }
    v[0] = g * u[1]; v[1] = g * u[2]; v[2] = g * u[3];
    return ARMCTL_OK;
}
