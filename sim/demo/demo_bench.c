/* demo_bench: timings for `make bench` from the demo's pieces.
 *
 * Prints `bench: NAME median_us=X p99_us=Y [vs=BASELINE ratio=R]` lines:
 *   demo_pd_gravity   one PD + g(q) control step through the armctl_model
 *                     descriptor, vs asking MuJoCo for the same g (mj_forward
 *                     at the state, then qfrc_bias), ratio = MuJoCo / ours;
 *   render_frame      one 640x480 armsim_render_frame (shadows off, then on);
 *   png_write         armsim_png_write of the demo's 1284x480 image.
 * Fast calls are timed in batches (per-call time = batch time / batch size).
 * Usage: demo_bench MODEL.xml [PNG_TMP_PATH] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mujoco/mujoco.h>

#include "armsim_png.h"
#include "armsim_render.h"
#include "demo_arm.h"
#include "demo_ctrl.h"

#define NSAMPLE 400
#define BATCH 200

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e6 * (double)ts.tv_sec + 1e-3 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sort t[n] and return median and 99th percentile. */
static void stats(double *t, int n, double *med, double *p99)
{
    int k = (int)ceil(0.99 * n) - 1;
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    *med = (n % 2) ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
    *p99 = t[k < 0 ? 0 : k];
}

int main(int argc, char **argv)
{
    char err[1000] = "";
    static double t_ours[NSAMPLE], t_mj[NSAMPLE];   /* in main: allowed by STYLE */
    double med, p99, med_mj, p99_mj, sink = 0.0;
    demo_pd_config pd;
    const double q_target[2] = {1.0, -0.7};
    mjModel *m;
    mjData *d;
    int s, b;

    if (argc < 2) {
        fprintf(stderr, "usage: demo_bench MODEL.xml [PNG_TMP_PATH]\n");
        return 2;
    }
    m = mj_loadXML(argv[1], NULL, err, sizeof err);
    if (m == NULL) {
        fprintf(stderr, "demo_bench: cannot load %s: %s\n", argv[1], err);
        return 2;
    }
    d = mj_makeData(m);

    memset(&pd, 0, sizeof pd);
    pd.kp[0] = 60.0;
    pd.kp[1] = 30.0;
    pd.kv[0] = 8.0;
    pd.kv[1] = 3.0;
    pd.gravity = 1;
    for (s = 0; s < NSAMPLE; ++s) {
        double q[2], dq[2] = {0.1, -0.2}, u[2], t0;
        q[0] = -3.0 + 6.0 * s / NSAMPLE;
        q[1] = 0.5 * q[0];
        t0 = now_us();
        for (b = 0; b < BATCH; ++b) {
            q[1] += 1e-9;   /* defeat hoisting */
            demo_pd_control(&demo_vertical2_model, &pd, q, dq, q_target, u);
            sink += u[0];
        }
        t_ours[s] = (now_us() - t0) / BATCH;
        t0 = now_us();
        for (b = 0; b < BATCH / 10; ++b) {
            d->qpos[0] = q[0];
            d->qpos[1] = q[1];
            d->qvel[0] = 0.0;
            d->qvel[1] = 0.0;
            mj_forward(m, d);
            sink += d->qfrc_bias[0];
        }
        t_mj[s] = (now_us() - t0) / (BATCH / 10);
    }
    stats(t_ours, NSAMPLE, &med, &p99);
    stats(t_mj, NSAMPLE, &med_mj, &p99_mj);
    printf("bench: demo_pd_gravity median_us=%.4f p99_us=%.4f vs=mj_forward_qfrc_bias ratio=%.1f\n",
           med, p99, med_mj / med);
    printf("bench: mj_forward_qfrc_bias median_us=%.3f p99_us=%.3f\n", med_mj, p99_mj);

    {
        armsim_render r;
        int quality;
        unsigned char *rgb = malloc((size_t)m->vis.global.offwidth * m->vis.global.offheight * 3u);
        if (rgb == NULL)
            return 2;
        mj_resetData(m, d);
        mj_forward(m, d);
        for (quality = 0; quality < 2; ++quality) {
            double t[12];
            int n = quality ? 6 : 12;
            if (armsim_render_open(&r, m, 0, 0, "front", quality) != 0) {
                fprintf(stderr, "demo_bench: renderer failed\n");
                return 2;
            }
            armsim_render_frame(&r, m, d, NULL, 0, NULL, 0, rgb);   /* warm-up (shader JIT) */
            for (s = 0; s < n; ++s) {
                double t0 = now_us();
                armsim_render_frame(&r, m, d, NULL, 0, NULL, 0, rgb);
                t[s] = now_us() - t0;
            }
            armsim_render_close(&r);
            stats(t, n, &med, &p99);
            printf("bench: render_frame_%dx%d_%s median_us=%.0f p99_us=%.0f\n",
                   m->vis.global.offwidth, m->vis.global.offheight,
                   quality ? "shadows" : "fast", med, p99);
        }
        free(rgb);
    }

    {
        const char *path = argc > 2 ? argv[2] : "/tmp/armctl_demo_bench.png";
        int w = 2 * m->vis.global.offwidth + 4, h = m->vis.global.offheight, i;
        unsigned char *img = malloc((size_t)w * (size_t)h * 3u);
        double t[10];
        if (img == NULL)
            return 2;
        /* A demo-like image: flat areas plus a gradient. */
        for (i = 0; i < w * h; ++i) {
            img[3 * i + 0] = (unsigned char)(i % w < w / 2 ? 140 : 200);
            img[3 * i + 1] = (unsigned char)((i / w) * 255 / h);
            img[3 * i + 2] = 180;
        }
        for (s = 0; s < 10; ++s) {
            double t0 = now_us();
            if (armsim_png_write(path, img, w, h) != 0) {
                fprintf(stderr, "demo_bench: cannot write %s\n", path);
                return 2;
            }
            t[s] = now_us() - t0;
        }
        remove(path);
        stats(t, 10, &med, &p99);
        printf("bench: png_write_%dx%d median_us=%.0f p99_us=%.0f\n", w, h, med, p99);
        free(img);
    }
    mj_deleteData(d);
    mj_deleteModel(m);
    return sink == 12345.678 ? 3 : 0;   /* keep `sink` observable */
}
