/* armctl_consts: the public headers' integer constants and struct sizes as a
 * table in libarmctl, so bindings read them from the C instead of copying
 * numbers (tools/armctl/_ffi.py reads it once, at first use).
 *
 * Names are the C spellings ("ARMCTL_EINVAL", "ARMCTL_NMAX",
 * "ARMCTL_PATH_ORIENT_EULER", ...); struct sizes are "sizeof(armctl_model)".
 * Every status code of armctl/xmacro.h is in it. */
#ifndef ARMCTL_CONSTS_H
#define ARMCTL_CONSTS_H

typedef struct armctl_const {
    const char *name;
    long value;
} armctl_const;

/* The static table, ending with {NULL, 0}; *n (if n is not NULL) = its entries
 * before the terminator. */
const armctl_const *armctl_consts(int *n);

#endif
