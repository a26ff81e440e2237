/* armctl X-macro lists: the one place where the status codes and the Euler
 * axis codes are listed (as MuJoCo's mjxmacro.h lists its fields).
 *
 * Expand a list with a macro of your own:
 *     #define ROW(name, value, text) ...
 *     ARMCTL_STATUS_LIST(ROW)
 *     #undef ROW
 * status.h builds enum armctl_status and status.c armctl_strerror from the
 * first list; rot.c builds its axis table from the second. The Python
 * package never copies either: it reads the statuses from libarmctl's
 * constant table (consts.h) and the axis names from armctl_rot_axes_name(). */
#ifndef ARMCTL_XMACRO_H
#define ARMCTL_XMACRO_H

/* X(NAME, value, text): ARMCTL_<NAME> = value; text is what armctl_strerror
 * prints after the name. OK is 0, failures are negative and consecutive. */
#define ARMCTL_STATUS_LIST(X)                                                        \
    X(OK,          0, "success")                                                     \
    /* an argument is out of its documented range */                                 \
    X(EINVAL,     -1, "invalid argument")                                            \
    /* an input (or a result) is NaN or infinite */                                  \
    X(ENONFINITE, -2, "NaN or infinite value")                                       \
    /* matrix singular / not positive definite to working precision */               \
    X(ESINGULAR,  -3, "singular or not positive definite")                           \
    /* a dimension or buffer size is wrong or above ARMCTL_NMAX */                   \
    X(ESIZE,      -4, "wrong dimension or buffer size")                              \
    /* an iteration did not converge */                                              \
    X(ENOCONV,    -5, "iteration did not converge")                                  \
    /* a value is outside a physical limit (speed, joint range) */                   \
    X(ERANGE,     -6, "value outside its limit")                                     \
    /* a message buffer is truncated or has the wrong fingerprint */                 \
    X(EDECODE,    -7, "truncated or wrong-fingerprint message")                      \
    /* call not valid in the object's current state */                               \
    X(ESTATE,     -8, "not valid in the current state")                              \
    /* a file could not be opened, read or written (tools only, never in a tick) */  \
    X(EIO,        -9, "file could not be opened, read or written")

/* X(code, first, parity, repeat, frame): the 24 Euler axis codes of Gohlke's
 * transformations.py, id = position in this list (its _AXES2TUPLE order,
 * id = 12*frame + 4*first + 2*parity + repeat; lcmtypes/target_t.lcm uses
 * the same ids). Shoemake's tuple: first axis 0=x 1=y 2=z (of the
 * static-frame form); parity 1 if the axis sequence is odd (x z y); repeat 1
 * if first and last axes are the same (z y z); frame 1 = rotating axes
 * ('r'), handled as reversed static. */
#define ARMCTL_ROT_AXES_LIST(X)                                                      \
    X(sxyz, 0, 0, 0, 0) X(sxyx, 0, 0, 1, 0) X(sxzy, 0, 1, 0, 0) X(sxzx, 0, 1, 1, 0)  \
    X(syzx, 1, 0, 0, 0) X(syzy, 1, 0, 1, 0) X(syxz, 1, 1, 0, 0) X(syxy, 1, 1, 1, 0)  \
    X(szxy, 2, 0, 0, 0) X(szxz, 2, 0, 1, 0) X(szyx, 2, 1, 0, 0) X(szyz, 2, 1, 1, 0)  \
    X(rzyx, 0, 0, 0, 1) X(rxyx, 0, 0, 1, 1) X(ryzx, 0, 1, 0, 1) X(rxzx, 0, 1, 1, 1)  \
    X(rxzy, 1, 0, 0, 1) X(ryzy, 1, 0, 1, 1) X(rzxy, 1, 1, 0, 1) X(ryxy, 1, 1, 1, 1)  \
    X(ryxz, 2, 0, 0, 1) X(rzxz, 2, 0, 1, 1) X(rxyz, 2, 1, 0, 1) X(rzyz, 2, 1, 1, 1)

#endif
