/* Helpers shared by the controllers (osc.c, nullspace.c, joint_ctrl.c,
 * floating.c); private to core/src. */
#ifndef ARMCTL_CTRL_INTERNAL_H
#define ARMCTL_CTRL_INTERNAL_H

#include <math.h>
#include <stddef.h>

#include "armctl/model.h"

/* numpy's float64 pi and 2 pi (2 * pi is exact) */
#define ARMCTL_PI_ 3.141592653589793
#define ARMCTL_2PI_ 6.283185307179586

/* ((x + pi) mod 2 pi) - pi with numpy's (and Python's) floor modulo, so the
 * result is bit for bit abr_control's ((t - q + pi) % (2 pi)) - pi for x = t - q. */
static inline double armctl_wrap_angle_(double x)
{
    double r = fmod(x + ARMCTL_PI_, ARMCTL_2PI_);
    if (r != 0.0) {
        if (r < 0.0)
            r += ARMCTL_2PI_;
    } else {
        r = 0.0;
    }
    return r - ARMCTL_PI_;
}

/* M (n x n) += diag(armature) when use is set and the model has armature. */
static inline void armctl_add_armature_(const armctl_model *m, int use, double M[])
{
    if (!use || !m->armature)
        return;
    for (int i = 0; i < m->ndof; i++)
        M[(size_t)i * m->ndof + i] += m->armature[i];
}

/* Round a byte count up to a multiple of 8 (workspace carving). */
static inline size_t armctl_align8_(size_t b)
{
    return (b + 7u) & ~(size_t)7u;
}

#endif
