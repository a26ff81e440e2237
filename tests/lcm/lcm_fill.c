/* lcm_fill: generic fill/compare of armlcm messages (see lcm_fill.h). */
#include <stdio.h>
#include <string.h>
#include "lcm_fill.h"
#include "armlcm_arm_info_t.h"
#include "armlcm_command_t.h"
#include "armlcm_control_t.h"
#include "armlcm_driver_status_t.h"
#include "armlcm_gains_t.h"
#include "armlcm_hand_t.h"
#include "armlcm_obstacles_t.h"
#include "armlcm_path_request_t.h"
#include "armlcm_sim_command_t.h"
#include "armlcm_state_t.h"
#include "armlcm_status_t.h"
#include "armlcm_target_t.h"

const lcmfill_type lcmfill_types[] = {
    { "arm_info_t", armlcm_arm_info_t_get_type_info, sizeof(armlcm_arm_info_t) },
    { "command_t", armlcm_command_t_get_type_info, sizeof(armlcm_command_t) },
    { "control_t", armlcm_control_t_get_type_info, sizeof(armlcm_control_t) },
    { "driver_status_t", armlcm_driver_status_t_get_type_info, sizeof(armlcm_driver_status_t) },
    { "gains_t", armlcm_gains_t_get_type_info, sizeof(armlcm_gains_t) },
    { "hand_t", armlcm_hand_t_get_type_info, sizeof(armlcm_hand_t) },
    { "obstacles_t", armlcm_obstacles_t_get_type_info, sizeof(armlcm_obstacles_t) },
    { "path_request_t", armlcm_path_request_t_get_type_info, sizeof(armlcm_path_request_t) },
    { "sim_command_t", armlcm_sim_command_t_get_type_info, sizeof(armlcm_sim_command_t) },
    { "state_t", armlcm_state_t_get_type_info, sizeof(armlcm_state_t) },
    { "status_t", armlcm_status_t_get_type_info, sizeof(armlcm_status_t) },
    { "target_t", armlcm_target_t_get_type_info, sizeof(armlcm_target_t) },
};
const int lcmfill_ntypes = (int)(sizeof lcmfill_types / sizeof lcmfill_types[0]);

/* String values: one of these, chosen by the element's hash (lcmfill.py STRINGS,
 * same order). Static, so a filled message owns no memory; never free them
 * (decode_cleanup is only for decoded messages). */
static const char *const fill_strings[LCMFILL_NSTRINGS] = {
    "", "ur5", "joint0", "link6:com", "EE", "a much longer name with spaces",
    "sha256:0f1e2d3c4b5a69788796a5b4c3d2e1f0", "/work/sim/models/jaco2.xml",
};

const lcmfill_type *lcmfill_find(const char *name)
{
    for (int i = 0; i < lcmfill_ntypes; i++)
        if (!strcmp(lcmfill_types[i].name, name))
            return &lcmfill_types[i];
    return NULL;
}

int lcmfill_has_strings(const lcm_type_info_t *ti)
{
    unsigned char tmp[LCMFILL_MAX_STRUCT];
    lcm_field_t f;
    memset(tmp, 0, sizeof tmp);
    for (int i = 0; i < ti->num_fields(); i++) {
        if (ti->get_field(tmp, i, &f))
            continue;
        if (f.type == LCM_FIELD_STRING)
            return 1;
        if (f.type == LCM_FIELD_USER_TYPE && lcmfill_find(f.typestr) &&
            lcmfill_has_strings(lcmfill_find(f.typestr)->info()))
            return 1;
    }
    return 0;
}

static uint32_t fnv1a(const char *s)
{
    uint32_t h = 2166136261u;
    for (; *s; s++) {
        h ^= (uint8_t)*s;
        h *= 16777619u;
    }
    return h;
}

static int elements(const lcm_field_t *f)
{
    int n = 1;
    for (int d = 0; d < f->num_dim; d++)
        n *= f->dim_size[d];
    return n;
}

static size_t elem_size(const lcm_field_t *f)
{
    switch (f->type) {
    case LCM_FIELD_STRING: return sizeof(char *);
    case LCM_FIELD_USER_TYPE: return lcmfill_find(f->typestr) ? lcmfill_find(f->typestr)->size : 0;
    case LCM_FIELD_INT8_T: case LCM_FIELD_BYTE: case LCM_FIELD_BOOLEAN: return 1;
    case LCM_FIELD_INT16_T: return 2;
    case LCM_FIELD_INT32_T: case LCM_FIELD_FLOAT: return 4;
    case LCM_FIELD_INT64_T: case LCM_FIELD_DOUBLE: return 8;
    default: return 0;
    }
}

void lcmfill_fill(const lcm_type_info_t *ti, size_t size, void *msg, uint32_t seed)
{
    lcm_field_t f;
    memset(msg, 0, size);
    for (int i = 0; i < ti->num_fields(); i++) {
        uint32_t h;
        int n;
        if (ti->get_field(msg, i, &f))
            continue;
        h = fnv1a(f.name);
        n = elements(&f);
        for (int e = 0; e < n; e++) {
            /* must match tests/lcm/lcmfill.py value() */
            uint32_t k = h + 2654435761u * (uint32_t)(e + 1) + 40503u * seed;
            unsigned char *p = (unsigned char *)f.data + (size_t)e * elem_size(&f);
            switch (f.type) {
            case LCM_FIELD_STRING: *(const char **)p = fill_strings[(k >> 3) % LCMFILL_NSTRINGS]; break;
            case LCM_FIELD_USER_TYPE: {
                /* a nested type is filled as a message of its own with the same seed */
                const lcmfill_type *sub = lcmfill_find(f.typestr);
                if (sub)
                    lcmfill_fill(sub->info(), sub->size, p, seed);
                break;
            }
            case LCM_FIELD_INT8_T: *(int8_t *)p = (int8_t)((int)(k % 201u) - 100); break;
            case LCM_FIELD_BYTE: *(uint8_t *)p = (uint8_t)(k & 0xffu); break;
            case LCM_FIELD_BOOLEAN: *(int8_t *)p = (int8_t)((k >> 7) & 1u); break;
            case LCM_FIELD_INT16_T: *(int16_t *)p = (int16_t)((int32_t)(k % 60001u) - 30000); break;
            case LCM_FIELD_INT32_T: *(int32_t *)p = (int32_t)((int64_t)(k % 2000000001u) - 1000000000); break;
            case LCM_FIELD_INT64_T: *(int64_t *)p = (int64_t)((uint64_t)k * 6364136223846793005ull); break;
            case LCM_FIELD_FLOAT: *(float *)p = (float)((int32_t)(k % 20001u) - 10000) / 16.0f; break;
            case LCM_FIELD_DOUBLE: *(double *)p = (double)((int64_t)(k % 2000001u) - 1000000) / 1024.0; break;
            default: break;
            }
        }
    }
}

int lcmfill_compare(const lcm_type_info_t *ti, const void *a, const void *b, char *why, size_t whylen)
{
    lcm_field_t fa, fb;
    for (int i = 0; i < ti->num_fields(); i++) {
        size_t es;
        int n;
        if (ti->get_field(a, i, &fa) || ti->get_field(b, i, &fb))
            continue;
        es = elem_size(&fa);
        n = elements(&fa);
        for (int e = 0; e < n; e++) {
            const char *pa = (const char *)fa.data + (size_t)e * es, *pb = (const char *)fb.data + (size_t)e * es;
            if (fa.type == LCM_FIELD_STRING) {
                const char *sa = *(const char *const *)(const void *)pa, *sb = *(const char *const *)(const void *)pb;
                if ((!sa) != (!sb) || (sa && strcmp(sa, sb))) {
                    snprintf(why, whylen, "field %s[%d] differs (\"%s\" != \"%s\")", fa.name, e,
                             sa ? sa : "(null)", sb ? sb : "(null)");
                    return 1;
                }
                continue;
            }
            if (fa.type == LCM_FIELD_USER_TYPE) {
                const lcmfill_type *sub = lcmfill_find(fa.typestr);
                char inner[128];
                if (!sub) {
                    snprintf(why, whylen, "field %s: unknown nested type %s", fa.name, fa.typestr);
                    return 1;
                }
                if (lcmfill_compare(sub->info(), pa, pb, inner, sizeof inner)) {
                    snprintf(why, whylen, "field %s.%s", fa.name, inner);
                    return 1;
                }
                continue;
            }
            if (memcmp(pa, pb, es)) {
                snprintf(why, whylen, "field %s[%d] differs", fa.name, e);
                return 1;
            }
        }
    }
    if (whylen)
        why[0] = '\0';
    return 0;
}
