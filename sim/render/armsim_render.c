/* armsim_render: OSMesa + MuJoCo offscreen rendering; see armsim_render.h.
 *
 * Call sequence (platform-notes.md section 5): OSMesa context made current on
 * a buffer, then MuJoCo scene + context, mjr_setBuffer(mjFB_OFFSCREEN), and per
 * frame mjv_updateScene / mjr_render / mjr_overlay / mjr_readPixels, then flip
 * rows because GL reads bottom-up. */
#include "armsim_render.h"

#include <assert.h>
#include <stdlib.h>
#include <string.h>
#include <GL/osmesa.h>

#include "armctl/status.h"

int armsim_render_open(armsim_render *r, const mjModel *m, int width, int height,
                       const char *camera, int quality)
{
    OSMesaContext ctx;
    int camid = -1;

    assert(r != NULL && m != NULL);
    memset(r, 0, sizeof *r);
    if (width == 0)
        width = m->vis.global.offwidth;
    if (height == 0)
        height = m->vis.global.offheight;
    if (width <= 0 || height <= 0 || width > m->vis.global.offwidth ||
        height > m->vis.global.offheight)
        return ARMCTL_ESIZE;
    if (camera != NULL) {
        camid = mj_name2id(m, mjOBJ_CAMERA, camera);
        if (camid < 0)
            return ARMCTL_EINVAL;
    }

    ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, NULL);
    if (ctx == NULL)
        return ARMCTL_ESTATE;
    r->glbuf = malloc((size_t)width * (size_t)height * 4u);
    if (r->glbuf == NULL ||
        !OSMesaMakeCurrent(ctx, r->glbuf, GL_UNSIGNED_BYTE, width, height)) {
        free(r->glbuf);
        r->glbuf = NULL;
        OSMesaDestroyContext(ctx);
        return ARMCTL_ESTATE;
    }
    r->osmesa = ctx;
    r->width = width;
    r->height = height;

    mjv_defaultCamera(&r->cam);
    if (camid >= 0) {
        r->cam.type = mjCAMERA_FIXED;
        r->cam.fixedcamid = camid;
    } else {
        mjv_defaultFreeCamera(m, &r->cam);
    }
    mjv_defaultOption(&r->opt);
    mjv_defaultScene(&r->scn);
    mjr_defaultContext(&r->con);
    /* Room for the model's geoms plus our markers. */
    mjv_makeScene(m, &r->scn, 1000 + ARMSIM_RENDER_MAXMARK);
    mjr_makeContext(m, &r->con, mjFONTSCALE_150);
    mjr_setBuffer(mjFB_OFFSCREEN, &r->con);
    if (r->con.currentBuffer != mjFB_OFFSCREEN) {
        armsim_render_close(r);
        return ARMCTL_ESTATE;
    }
    r->scn.flags[mjRND_SHADOW] = quality ? 1 : 0;
    r->scn.flags[mjRND_REFLECTION] = quality ? 1 : 0;
    return ARMCTL_OK;
}

int armsim_render_frame(armsim_render *r, const mjModel *m, mjData *d,
                        const armsim_render_marker *marks, int nmark,
                        const armsim_render_text *texts, int ntext, unsigned char *rgb)
{
    static const mjtNum eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    mjrRect viewport;
    int i, y;
    size_t rowbytes;

    assert(r != NULL && r->osmesa != NULL && m != NULL && d != NULL && rgb != NULL);
    assert(nmark == 0 || marks != NULL);
    assert(ntext == 0 || texts != NULL);
    if (nmark < 0 || nmark > ARMSIM_RENDER_MAXMARK || ntext < 0 || ntext > ARMSIM_RENDER_MAXTEXT)
        return ARMCTL_ESIZE;

    /* Another renderer may have been made current on this thread since. */
    OSMesaMakeCurrent((OSMesaContext)r->osmesa, r->glbuf, GL_UNSIGNED_BYTE, r->width, r->height);
    mjr_setBuffer(mjFB_OFFSCREEN, &r->con);

    mjv_updateScene(m, d, &r->opt, NULL, &r->cam, mjCAT_ALL, &r->scn);
    for (i = 0; i < nmark && r->scn.ngeom < r->scn.maxgeom; ++i) {
        mjtNum size[3];
        const double *a = marks[i].pos, *b = marks[i].to;
        mjvGeom *g = &r->scn.geoms[r->scn.ngeom++];
        size[0] = size[1] = size[2] = marks[i].radius;
        mjv_initGeom(g, mjGEOM_SPHERE, size, a, eye, marks[i].rgba);
        if (marks[i].to_valid)
            mjv_makeConnector(g, mjGEOM_CAPSULE, marks[i].radius, a[0], a[1], a[2], b[0], b[1], b[2]);
        g->category = mjCAT_DECOR;
    }

    viewport.left = 0;
    viewport.bottom = 0;
    viewport.width = r->width;
    viewport.height = r->height;
    mjr_render(viewport, &r->scn, &r->con);
    for (i = 0; i < ntext; ++i)
        mjr_overlay(texts[i].font, texts[i].gridpos, viewport, texts[i].left,
                    texts[i].right, &r->con);
    mjr_readPixels(rgb, NULL, viewport, &r->con);

    /* GL rows are bottom-up: swap row y with row h-1-y, 3 bytes at a time
     * so no row-sized scratch buffer is needed. */
    rowbytes = (size_t)r->width * 3u;
    for (y = 0; y < r->height / 2; ++y) {
        unsigned char *a = rgb + (size_t)y * rowbytes;
        unsigned char *b = rgb + (size_t)(r->height - 1 - y) * rowbytes;
        size_t k;
        for (k = 0; k < rowbytes; ++k) {
            unsigned char t = a[k];
            a[k] = b[k];
            b[k] = t;
        }
    }
    return ARMCTL_OK;
}

void armsim_render_close(armsim_render *r)
{
    assert(r != NULL);
    if (r->osmesa == NULL)
        return;
    OSMesaMakeCurrent((OSMesaContext)r->osmesa, r->glbuf, GL_UNSIGNED_BYTE, r->width, r->height);
    mjr_freeContext(&r->con);
    mjv_freeScene(&r->scn);
    OSMesaDestroyContext((OSMesaContext)r->osmesa);
    free(r->glbuf);
    memset(r, 0, sizeof *r);
}

void armsim_render_blit(unsigned char *dst, int dw, int dh, const unsigned char *src,
                        int w, int h, int x0, int y0)
{
    int y, x_from, x_to;

    assert(dst != NULL && src != NULL);
    x_from = x0 < 0 ? -x0 : 0;                 /* first source column inside dst */
    x_to = (x0 + w > dw) ? dw - x0 : w;        /* one past the last */
    if (x_to <= x_from)
        return;
    for (y = 0; y < h; ++y) {
        int dy = y0 + y;
        if (dy < 0 || dy >= dh)
            continue;
        memcpy(dst + ((size_t)dy * (size_t)dw + (size_t)(x0 + x_from)) * 3u,
               src + ((size_t)y * (size_t)w + (size_t)x_from) * 3u,
               (size_t)(x_to - x_from) * 3u);
    }
}
