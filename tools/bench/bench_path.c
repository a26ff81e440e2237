/* bench_path: cost of planning a 1 m path at dt = 1 ms in C.
 *
 * Measures (a) plan + write every row into a caller buffer (the whole path,
 * the counterpart of abr_control's generate_path), 6-D and 12-D, and (b) one
 * streamed row (armctl_path_next), the per-tick cost in a control loop.
 * Prints `bench: NAME median_us=X p99_us=Y` lines; tools/bench/bench_path.py
 * runs this binary and adds the Python and numpy numbers and the ratios. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "armctl/path.h"
#include "bench_timing.h"

#define REPS 200
#define MAXROWS 4000

static void report(const char *name, double *t, int n)
{
    double med, p99;
    bench_stats(t, n, &med, &p99);
    printf("bench: %s median_us=%.3f p99_us=%.3f\n", name, med, p99);
}

int main(void)
{
    static double mem[1000 * 4], rows[MAXROWS * 12], times[REPS];
    static double tick[MAXROWS];
    armctl_path_pos_profile pos;
    armctl_path_vel_profile vel;
    armctl_path p;
    armctl_path_request r;
    if (armctl_path_pos_linear(&pos, 1000) || armctl_path_vel_gaussian(&vel, 1e-3, 1.0, 3.0)
        || armctl_path_init(&p, &pos, &vel, "rxyz", mem, sizeof mem)) {
        fprintf(stderr, "bench_path: setup failed\n");
        return 1;
    }
    armctl_path_request_default(&r);
    r.target_position[0] = 0.48;   /* |target - start| = 1 m */
    r.target_position[1] = 0.6;
    r.target_position[2] = 0.64;
    r.max_velocity = 1.0;

    for (int pass = 0; pass < 2; pass++) {
        r.orientation = pass ? ARMCTL_PATH_ORIENT_EULER : ARMCTL_PATH_ORIENT_NONE;
        r.target_orientation[0] = 0.4;
        r.target_orientation[2] = 1.2;
        for (int i = 0; i < REPS; i++) {
            double t0 = bench_now_us();
            if (armctl_path_generate(&p, &r) || armctl_path_write(&p, rows, MAXROWS)) {
                fprintf(stderr, "bench_path: plan failed\n");
                return 1;
            }
            times[i] = bench_now_us() - t0;
        }
        report(pass ? "path_c_12d" : "path_c", times, REPS);
        if (!pass)
            printf("bench-info: path_c rows=%d cruise=%.6f time_to_converge=%.6f\n",
                   armctl_path_n_timesteps(&p), armctl_path_cruise_velocity(&p),
                   armctl_path_time_to_converge(&p));
    }
    /* per-row streaming cost, 12-D; each sample is one call (timer overhead included) */
    int n = armctl_path_n_timesteps(&p);
    armctl_path_reset(&p);
    double row[12];
    for (int k = 0; k < n; k++) {
        double t0 = bench_now_us();
        armctl_path_next(&p, row);
        tick[k] = bench_now_us() - t0;
    }
    report("path_c_next_row_12d", tick, n);
    return 0;
}
