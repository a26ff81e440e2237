/* Names for armctl_status codes. */
#include "armctl/status.h"

const char *armctl_strerror(int status)
{
    switch (status) {
    case ARMCTL_OK:         return "ARMCTL_OK: success";
    case ARMCTL_EINVAL:     return "ARMCTL_EINVAL: invalid argument";
    case ARMCTL_ENONFINITE: return "ARMCTL_ENONFINITE: NaN or infinite value";
    case ARMCTL_ESINGULAR:  return "ARMCTL_ESINGULAR: singular or not positive definite";
    case ARMCTL_ESIZE:      return "ARMCTL_ESIZE: wrong dimension or buffer size";
    case ARMCTL_ENOCONV:    return "ARMCTL_ENOCONV: iteration did not converge";
    case ARMCTL_ERANGE:     return "ARMCTL_ERANGE: value outside its limit";
    case ARMCTL_EDECODE:    return "ARMCTL_EDECODE: truncated or wrong-fingerprint message";
    case ARMCTL_ESTATE:     return "ARMCTL_ESTATE: not valid in the current state";
    case ARMCTL_EIO:        return "ARMCTL_EIO: file could not be opened, read or written";
    default:                return "ARMCTL_E?: unknown status";
    }
}
