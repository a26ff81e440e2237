/* armsim_png: a minimal PNG writer (8-bit RGB, no interlace) on top of zlib.
 *
 * Exists so the simulator and the demo can save frames without lodepng or
 * ImageMagick. Trade-offs: every row uses filter 0 (None), which compresses a
 * little worse than adaptive filtering but keeps the writer tiny; the zlib
 * stream is deflated row by row into a fixed stack buffer and emitted as a
 * sequence of IDAT chunks, so the writer itself allocates nothing (zlib's
 * own deflate state is the only heap use). */
#ifndef ARMSIM_PNG_H
#define ARMSIM_PNG_H

#include <stdio.h>

/* Largest width/height accepted (PNG allows 2^31 - 1; this keeps row sizes sane). */
#define ARMSIM_PNG_MAXDIM 16384

/* Write an RGB image to the open stream `f` as a PNG.
 * rgb: h x w x 3 bytes, top row first. Returns ARMCTL_OK, ARMCTL_EINVAL for a
 * bad size, or ARMCTL_EIO if zlib or the stream fails. */
int armsim_png_write_stream(FILE *f, const unsigned char *rgb /* h x w x 3 */, int w, int h);

/* Write an RGB image to the file at `path` (created or truncated).
 * Returns ARMCTL_OK, ARMCTL_EINVAL (bad size), or
 * ARMCTL_EIO (path cannot be opened, write/zlib failure; the partial file is left in place). */
int armsim_png_write(const char *path, const unsigned char *rgb /* h x w x 3 */, int w, int h);

#endif
