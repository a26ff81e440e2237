/* lcm_fill: generic fill/compare of armlcm messages (see lcm_fill.h). */
#include <stdio.h>
#include <string.h>
#include "lcm_fill.h"
#include "armlcm_command_t.h"
#include "armlcm_control_t.h"
#include "armlcm_gains_t.h"
#include "armlcm_path_request_t.h"
#include "armlcm_state_t.h"
#include "armlcm_status_t.h"
#include "armlcm_target_t.h"

const lcmfill_type lcmfill_types[] = {
    { "command_t", armlcm_command_t_get_type_info, sizeof(armlcm_command_t) },
    { "control_t", armlcm_control_t_get_type_info, sizeof(armlcm_control_t) },
    { "gains_t", armlcm_gains_t_get_type_info, sizeof(armlcm_gains_t) },
    { "path_request_t", armlcm_path_request_t_get_type_info, sizeof(armlcm_path_request_t) },
    { "state_t", armlcm_state_t_get_type_info, sizeof(armlcm_state_t) },
    { "status_t", armlcm_status_t_get_type_info, sizeof(armlcm_status_t) },
    { "target_t", armlcm_target_t_get_type_info, sizeof(armlcm_target_t) },
};
const int lcmfill_ntypes = (int)(sizeof lcmfill_types / sizeof lcmfill_types[0]);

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

static size_t elem_size(lcm_field_type_t t)
{
    switch (t) {
    case LCM_FIELD_INT8_T: case LCM_FIELD_BYTE: case LCM_FIELD_BOOLEAN: return 1;
    case LCM_FIELD_INT16_T: return 2;
    case LCM_FIELD_INT32_T: case LCM_FIELD_FLOAT: return 4;
    case LCM_FIELD_INT64_T: case LCM_FIELD_DOUBLE: return 8;
    default: return 0;  /* strings and nested types: not used in armlcm */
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
            unsigned char *p = (unsigned char *)f.data + (size_t)e * elem_size(f.type);
            switch (f.type) {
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
        es = elem_size(fa.type);
        n = elements(&fa);
        for (int e = 0; e < n; e++) {
            if (memcmp((const char *)fa.data + (size_t)e * es, (const char *)fb.data + (size_t)e * es, es)) {
                snprintf(why, whylen, "field %s[%d] differs", fa.name, e);
                return 1;
            }
        }
    }
    if (whylen)
        why[0] = '\0';
    return 0;
}
