/* armsim_render: headless MuJoCo rendering through OSMesa into an RGB buffer.
 *
 * One armsim_render owns an OSMesa context, a MuJoCo scene and a MuJoCo
 * render context for one model; each armsim_render_frame() draws the model's
 * current mjData from a camera into a caller-owned, top-row-first RGB buffer,
 * optionally with extra marker spheres and caption text (mjr_overlay).
 * Shared by `make demo` and the simulator driver.
 *
 * Trade-offs: software rendering (llvmpipe) costs ~20 ms per 640x480 frame
 * with shadows and reflections off, 70-150 ms with them on, so `quality`
 * is off by default. The frame size is bounded by the model's
 * <visual><global offwidth offheight> (MuJoCo's offscreen buffer). Setup
 * allocates (MuJoCo's scene, OSMesa's colour buffer); drawing a frame does
 * not allocate on our side. Link with -lOSMesa (never -lGL before it) and
 * -lmujoco. One thread: an OSMesa context is current on the thread that
 * opened or last drew with it. */
#ifndef ARMSIM_RENDER_H
#define ARMSIM_RENDER_H

#include <mujoco/mujoco.h>

/* Upper bounds for per-frame decorations. */
#define ARMSIM_RENDER_MAXMARK 32
#define ARMSIM_RENDER_MAXTEXT 4

typedef struct armsim_render {
    void *osmesa;              /* OSMesaContext (opaque here so users need no GL headers) */
    unsigned char *glbuf;      /* OSMesa's default colour buffer, width x height x 4 */
    int width, height;         /* frame size in pixels */
    mjvScene scn;
    mjrContext con;
    mjvOption opt;
    mjvCamera cam;
} armsim_render;

/* Extra geometry drawn into the scene (not part of the model), e.g. a target:
 * a sphere at pos, or (to_valid != 0) a capsule from pos to `to`. */
typedef struct armsim_render_marker {
    double pos[3];    /* world position (sphere centre / capsule start), m */
    double to[3];     /* capsule end, m; used when to_valid */
    int to_valid;     /* 0: sphere, 1: capsule pos -> to */
    double radius;    /* m */
    float rgba[4];    /* colour, alpha < 1 for a ghost */
} armsim_render_marker;

/* Caption drawn over the frame with mjr_overlay. */
typedef struct armsim_render_text {
    int gridpos;          /* mjGRID_TOPLEFT, mjGRID_TOPRIGHT, mjGRID_BOTTOMLEFT, mjGRID_BOTTOMRIGHT */
    int font;             /* mjFONT_NORMAL, mjFONT_SHADOW or mjFONT_BIG */
    const char *left;     /* left column (may contain '\n'), not NULL */
    const char *right;    /* right column, NULL for none */
} armsim_render_text;

/* Open a renderer for model m. width/height 0 mean the model's offwidth/offheight;
 * larger than those is ARMCTL_ESIZE. camera: name of a model camera, or NULL for
 * MuJoCo's default free camera (ARMCTL_EINVAL if the name is unknown). quality != 0
 * turns shadows and reflections on. Returns ARMCTL_OK, or ARMCTL_ESTATE if OSMesa
 * or the GL context cannot be created (then nothing needs closing). */
int armsim_render_open(armsim_render *r, const mjModel *m, int width, int height,
                       const char *camera, int quality);

/* Draw d (as last computed by mj_forward/mj_step) with nmark markers and ntext
 * captions into rgb, top row first. Returns ARMCTL_OK, or ARMCTL_ESIZE if nmark or
 * ntext exceed the bounds above. */
int armsim_render_frame(armsim_render *r, const mjModel *m, mjData *d,
                        const armsim_render_marker *marks, int nmark,
                        const armsim_render_text *texts, int ntext,
                        unsigned char *rgb /* height x width x 3 */);

/* Release everything armsim_render_open created. Safe on a closed renderer. */
void armsim_render_close(armsim_render *r);

/* Copy an h x w x 3 image into the rectangle at column x0, row y0 of a
 * dh x dw x 3 image (clipped to it); used to compose panels. */
void armsim_render_blit(unsigned char *dst /* dh x dw x 3 */, int dw, int dh,
                        const unsigned char *src /* h x w x 3 */, int w, int h, int x0, int y0);

#endif
