/* The constant table of armctl/consts.h. A constant a binding needs is added
 * here by name (the value always comes from its header), never copied. */
#include "armctl/consts.h"

#include "armctl/model.h"
#include "armctl/path.h"
#include "armctl/rot.h"
#include "armctl/status.h"

#define C_(name) {#name, (long)(name)},
#define SIZE_(type) {"sizeof(" #type ")", (long)sizeof(type)},
#define STATUS_(name, value, text) C_(ARMCTL_##name)

static const armctl_const TABLE[] = {
    ARMCTL_STATUS_LIST(STATUS_)
    C_(ARMCTL_NMAX)
    C_(ARMCTL_MODEL_ABI_VERSION)
    C_(ARMCTL_ROT_NAXES)
    C_(ARMCTL_JOINT_HINGE) C_(ARMCTL_JOINT_SLIDE)
    C_(ARMCTL_FRAME_BODY) C_(ARMCTL_FRAME_COM) C_(ARMCTL_FRAME_JOINT) C_(ARMCTL_FRAME_SITE)
    C_(ARMCTL_PATH_ORIENT_NONE) C_(ARMCTL_PATH_ORIENT_EULER) C_(ARMCTL_PATH_ORIENT_QUAT)
    C_(ARMCTL_PATH_ANGVEL_EULER_RATES)
    SIZE_(armctl_model)
    SIZE_(armctl_path_request)
    {0, 0}
};

const armctl_const *armctl_consts(int *n)
{
    if (n)
        *n = (int)(sizeof TABLE / sizeof TABLE[0]) - 1;
    return TABLE;
}
