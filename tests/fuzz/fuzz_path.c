/* libFuzzer target: a PATH request as the daemon takes it, from the raw
 * LCM buffer to streamed rows: checked decode, armctl_msg_check_path_request,
 * the profiles it builds (armctl_msg_path_profiles), armctl_path_generate,
 * then the rows.
 *
 * Properties, beyond "no crash, no ASan/UBSan report":
 *   - a PATH the check accepts builds its profiles;
 *   - and the planner plans it, except for the reasons msg_check.h leaves to
 *     the planner because they depend on the path's length and turn (end
 *     speeds above the cruise limit, a path too short to change speed, a
 *     plan of more rows than an int counts, a zero move, an angular limit
 *     that underflows); anything else aborts (issue 16 defect 3 was such a
 *     PATH: a Gaussian n_sigma ~ 10 failed with EINVAL after planning);
 *   - every row of a plan is finite, speeds stay within max_velocity, and
 *     the last row is the target exactly.
 * What the daemon does before planning is done here too: a start_from_current
 * request starts at a fixed pose, quaternions (accepted within 1e-3 of unit
 * norm) are normalised. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include "msg_decode.h"
#include "msg_check.h"
#include "armctl/path.h"
#include "armctl/rot.h"

#define die(...) do { fprintf(stderr, "fuzz_path: " __VA_ARGS__); fputc('\n', stderr); abort(); } while (0)

/* Rows streamed one by one up to this count; longer plans are sampled. */
#define STREAM_MAX 4000
#define SAMPLES 2000

static void normalise(const double in[4], double out[4])
{
    if (armctl_rot_quat_normalize(in, out))
        die("an accepted quaternion does not normalise");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static armlcm_path_request_t m;
    static double table[ARMLCM_PATH_REQUEST_T_MAX_SAMPLE_POINTS * 4];
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    armctl_path p;
    armctl_path_request r;
    int reason;

    if (armctl_msg_decode_path_request(data, size, &m, &reason) != ARMCTL_OK)
        return 0;
    if (armctl_msg_check_path_request(&m, 0, &reason) != ARMCTL_OK)
        return 0;
    int rc = armctl_msg_path_profiles(&m, &pos, &vel);
    if (rc)
        die("accepted PATH does not build its profiles: %d (%s / %s)", rc,
            pos.err_arg ? pos.err_arg : "-", vel.err_arg ? vel.err_arg : "-");

    armctl_path_request_default(&r);
    r.max_velocity = m.max_velocity;
    r.start_velocity = m.start_velocity;
    r.target_velocity = m.target_velocity;
    memcpy(r.target_position, m.target_position, sizeof r.target_position);
    if (m.start_from_current) {
        const double here[3] = { 0.1, -0.2, 0.3 };
        memcpy(r.start_position, here, sizeof here);
    } else {
        memcpy(r.start_position, m.start_position, sizeof r.start_position);
    }
    const char *axes = NULL;
    switch (m.orient_repr) {
    case ARMLCM_PATH_REQUEST_T_ORIENT_QUAT: {
        const double id[4] = { 1, 0, 0, 0 };
        r.orientation = ARMCTL_PATH_ORIENT_QUAT;
        normalise(m.start_from_current ? id : m.start_quat, r.start_orientation);
        normalise(m.target_quat, r.target_orientation);
        r.max_angular_velocity = m.max_angular_velocity;
        break;
    }
    case ARMLCM_PATH_REQUEST_T_ORIENT_EULER:
        r.orientation = ARMCTL_PATH_ORIENT_EULER;
        axes = armctl_rot_axes_name(m.euler_axes);
        if (!m.start_from_current)
            memcpy(r.start_orientation, m.start_euler, 3 * sizeof(double));
        memcpy(r.target_orientation, m.target_euler, 3 * sizeof(double));
        r.max_angular_velocity = m.max_angular_velocity;
        break;
    default:
        break;
    }
    if ((rc = armctl_path_init(&p, &pos, &vel, axes, table, sizeof table)))
        die("init of accepted PATH failed: %d %s", rc, p.err_arg ? p.err_arg : "-");
    rc = armctl_path_generate(&p, &r);
    if (rc) {
        const char *a = p.err_arg ? p.err_arg : "";
        int ok = (rc == ARMCTL_ERANGE && (!strcmp(a, "start_velocity") || !strcmp(a, "target_velocity")
                                          || !strcmp(a, "max_angular_velocity") || !strcmp(a, "vel_profile")))
                 || rc == ARMCTL_ESIZE
                 || (rc == ARMCTL_EINVAL && !strcmp(a, "target_position"));
        if (!ok)
            die("accepted PATH not planned: %s (%s)", armctl_strerror(rc), a);
        return 0;
    }

    double row[12];
    int n = armctl_path_n_timesteps(&p), len = armctl_path_row_len(&p);
    double vlim = r.max_velocity * (1.0 + 1e-9) + 1e-300;
    for (int k = 0; k < (n <= STREAM_MAX ? n : SAMPLES); k++) {
        if (n <= STREAM_MAX)
            rc = armctl_path_next(&p, row);
        else
            rc = armctl_path_sample(&p, armctl_path_time_to_converge(&p) * k / (SAMPLES - 1), row);
        if (rc)
            die("row %d of %d: %s", k, n, armctl_strerror(rc));
        for (int c = 0; c < len; c++)
            if (!isfinite(row[c]))
                die("row %d of %d: column %d is %g", k, n, c, row[c]);
        if (!p.pure_rot && sqrt(row[3] * row[3] + row[4] * row[4] + row[5] * row[5]) > vlim)
            die("row %d: speed above max_velocity %g", k, r.max_velocity);
    }
    /* the last streamed row, and the row at any t past the end (INFINITY: a
     * finite "late" time can still be inside a plan of tiny speed and huge dt) */
    for (int pass = n <= STREAM_MAX ? 0 : 1; pass < 2; pass++) {
        if (pass == 1 && (rc = armctl_path_sample(&p, INFINITY, row)))
            die("last row: %s", armctl_strerror(rc));
        for (int i = 0; i < 3; i++)
            if (row[i] != p.target[i])
                die("%s misses the target: %.17g vs %.17g", pass ? "sample(inf)" : "last row",
                    row[i], p.target[i]);
    }
    return 0;
}
