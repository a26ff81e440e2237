/* armctl status codes: every fallible core function returns one.
 * ARMCTL_OK is 0; failures are negative so `if (rc < 0)` and `if (rc)` both work.
 * Programmer errors (NULL where forbidden, n > ARMCTL_NMAX) are asserts, not statuses.
 * The codes and their texts are listed once, in armctl/xmacro.h. */
#ifndef ARMCTL_STATUS_H
#define ARMCTL_STATUS_H

#include "armctl/xmacro.h"

/* Largest matrix dimension / joint count the core handles with stack memory.
 * Overridable (-DARMCTL_NMAX=7 shrinks every stack frame, e.g. for a
 * microcontroller); the library and every file including these headers must
 * be built with the same value (armctl_null's layout depends on it). */
#ifndef ARMCTL_NMAX
#define ARMCTL_NMAX 16
#endif

#define ARMCTL_STATUS_ENUM_(name, value, text) ARMCTL_##name = value,
typedef enum armctl_status {
    ARMCTL_STATUS_LIST(ARMCTL_STATUS_ENUM_)
} armctl_status;
#undef ARMCTL_STATUS_ENUM_

/* Static, human-readable name of a status ("ARMCTL_EINVAL: invalid argument"); never NULL. */
const char *armctl_strerror(int status);

#endif
