/* Names for armctl_status codes, from the one list in armctl/xmacro.h. */
#include "armctl/status.h"

const char *armctl_strerror(int status)
{
    switch (status) {
#define CASE(name, value, text) case ARMCTL_##name: return "ARMCTL_" #name ": " text;
    ARMCTL_STATUS_LIST(CASE)
#undef CASE
    default: return "ARMCTL_E?: unknown status";
    }
}
