/* lcm_fill: fill and compare any armlcm message field by field, through the
 * introspection tables lcm-gen writes with --c-typeinfo, so every field of
 * every type is covered without per-type test code (a field added to a .lcm
 * file is tested automatically).
 *
 * Values are a deterministic function of (field name, flat element index,
 * seed) that tests/lcm/lcmfill.py computes identically in Python; doubles
 * are multiples of 1/1024 so both sides get bit-identical values. Values are
 * arbitrary (they need not pass msg_check): this is about the wire format.
 * Strings point to static literals (one of LCMFILL_NSTRINGS, by hash); a
 * nested type is filled as its own message with the same seed. */
#ifndef LCM_FILL_H
#define LCM_FILL_H

#include <stddef.h>
#include <stdint.h>
#include <lcm/lcm_coretypes.h>

typedef struct lcmfill_type {
    const char *name;                         /* "state_t" ... */
    const lcm_type_info_t *(*info)(void);     /* armlcm_<name>_get_type_info */
    size_t size;                              /* sizeof(armlcm_<name>) */
} lcmfill_type;

/* Every armlcm type, in the order of lcmtypes/ (file names sorted). */
extern const lcmfill_type lcmfill_types[];
extern const int lcmfill_ntypes;

/* Number of distinct string values (lcmfill.py STRINGS). */
#define LCMFILL_NSTRINGS 8

/* The entry of lcmfill_types named `name` ("gains_t"), or NULL. */
const lcmfill_type *lcmfill_find(const char *name);
/* 1 if the type has a string field (itself or in a nested type): its C decoder
 * allocates and it has no exact encoded size (only arm_info_t). */
int lcmfill_has_strings(const lcm_type_info_t *ti);

/* Largest struct_size() of any armlcm type (bytes), for caller buffers. */
#define LCMFILL_MAX_STRUCT 4096

/* Zero *msg (size bytes) and fill every field of it (of type ti) from `seed`.
 * (size is passed because typeinfo's struct_size is cast to the wrong return type.) */
void lcmfill_fill(const lcm_type_info_t *ti, size_t size, void *msg, uint32_t seed);
/* 0 if every field of a and b is identical, else 1 with the first
 * difference described in why[0..whylen). */
int lcmfill_compare(const lcm_type_info_t *ti, const void *a, const void *b, char *why, size_t whylen);

#endif
