/* armctl status codes: every fallible core function returns one.
 * ARMCTL_OK is 0; failures are negative so `if (rc < 0)` and `if (rc)` both work.
 * Programmer errors (NULL where forbidden, n > ARMCTL_NMAX) are asserts, not statuses. */
#ifndef ARMCTL_STATUS_H
#define ARMCTL_STATUS_H

/* Largest matrix dimension / joint count the core handles with stack memory. */
#define ARMCTL_NMAX 16

typedef enum armctl_status {
    ARMCTL_OK         =  0,
    ARMCTL_EINVAL     = -1,  /* an argument is out of its documented range */
    ARMCTL_ENONFINITE = -2,  /* an input (or a result) is NaN or infinite */
    ARMCTL_ESINGULAR  = -3,  /* matrix singular / not positive definite to working precision */
    ARMCTL_ESIZE      = -4,  /* a dimension or buffer size is wrong or above ARMCTL_NMAX */
    ARMCTL_ENOCONV    = -5,  /* an iteration did not converge */
    ARMCTL_ERANGE     = -6,  /* a value is outside a physical limit (speed, joint range) */
    ARMCTL_EDECODE    = -7,  /* a message buffer is truncated or has the wrong fingerprint */
    ARMCTL_ESTATE     = -8,  /* call not valid in the object's current state */
    ARMCTL_EIO        = -9   /* a file could not be opened, read or written (tools only, never in a tick) */
} armctl_status;

/* Static, human-readable name of a status ("ARMCTL_EINVAL: invalid argument"); never NULL. */
const char *armctl_strerror(int status);

#endif
