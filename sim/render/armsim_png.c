/* armsim_png: minimal zlib-based PNG writer; see armsim_png.h for the trade-offs. */
#include "armsim_png.h"

#include <assert.h>
#include <string.h>
#include <zlib.h>

#include "armctl/status.h"

/* Output buffer for deflate: each time it fills, it becomes one IDAT chunk. */
#define PNG_IDAT_CHUNK 16384

static void put_u32be(unsigned char *p, unsigned long v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* One chunk: length, type, data, CRC-32 over type + data. Returns 0 or -1. */
static int write_chunk(FILE *f, const char type[4], const unsigned char *data, size_t len)
{
    unsigned char hdr[8], crc_be[4];
    unsigned long crc;

    assert(len <= 0x7fffffffUL);
    put_u32be(hdr, (unsigned long)len);
    memcpy(hdr + 4, type, 4);
    crc = crc32(0L, Z_NULL, 0);
    crc = crc32(crc, hdr + 4, 4);
    if (len > 0)
        crc = crc32(crc, data, (uInt)len);
    put_u32be(crc_be, crc);
    if (fwrite(hdr, 1, 8, f) != 8)
        return -1;
    if (len > 0 && fwrite(data, 1, len, f) != len)
        return -1;
    if (fwrite(crc_be, 1, 4, f) != 4)
        return -1;
    return 0;
}

/* Run deflate on the current input; flush every full output buffer as IDAT.
 * flush is Z_NO_FLUSH or Z_FINISH. Returns 0 or -1. */
static int deflate_into_idat(FILE *f, z_stream *zs, unsigned char *out, int flush)
{
    int rc;
    do {
        rc = deflate(zs, flush);
        if (rc == Z_STREAM_ERROR)
            return -1;
        if (zs->avail_out == 0 || (flush == Z_FINISH && rc == Z_STREAM_END)) {
            size_t n = PNG_IDAT_CHUNK - zs->avail_out;  /* bytes produced since last chunk */
            if (n > 0 && write_chunk(f, "IDAT", out, n) != 0)
                return -1;
            zs->next_out = out;
            zs->avail_out = PNG_IDAT_CHUNK;
        }
    } while (zs->avail_in > 0 || (flush == Z_FINISH && rc != Z_STREAM_END));
    return 0;
}

int armsim_png_write_stream(FILE *f, const unsigned char *rgb, int w, int h)
{
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char filter_none = 0;
    unsigned char ihdr[13];
    unsigned char out[PNG_IDAT_CHUNK];  /* deflate output, one IDAT's worth */
    z_stream zs;
    int y, fail = 0;

    assert(f != NULL && rgb != NULL);
    if (w <= 0 || h <= 0 || w > ARMSIM_PNG_MAXDIM || h > ARMSIM_PNG_MAXDIM)
        return ARMCTL_EINVAL;

    put_u32be(ihdr, (unsigned long)w);
    put_u32be(ihdr + 4, (unsigned long)h);
    ihdr[8] = 8;   /* bit depth */
    ihdr[9] = 2;   /* colour type: truecolour RGB */
    ihdr[10] = 0;  /* compression: deflate */
    ihdr[11] = 0;  /* filter method 0 */
    ihdr[12] = 0;  /* no interlace */
    if (fwrite(signature, 1, 8, f) != 8 || write_chunk(f, "IHDR", ihdr, sizeof ihdr) != 0)
        return ARMCTL_EIO;

    memset(&zs, 0, sizeof zs);
    if (deflateInit(&zs, 6) != Z_OK)
        return ARMCTL_EIO;
    zs.next_out = out;
    zs.avail_out = PNG_IDAT_CHUNK;
    for (y = 0; y < h && !fail; ++y) {
        /* Each scanline: one filter-type byte, then w RGB triples. */
        zs.next_in = (Bytef *)&filter_none;  /* zlib's API is not const-correct; it only reads */
        zs.avail_in = 1;
        fail = deflate_into_idat(f, &zs, out, Z_NO_FLUSH) != 0;
        if (fail)
            break;
        zs.next_in = (Bytef *)(rgb + (size_t)y * (size_t)w * 3u);
        zs.avail_in = (uInt)((size_t)w * 3u);
        fail = deflate_into_idat(f, &zs, out, Z_NO_FLUSH) != 0;
    }
    if (!fail) {
        zs.next_in = Z_NULL;
        zs.avail_in = 0;
        fail = deflate_into_idat(f, &zs, out, Z_FINISH) != 0;
    }
    deflateEnd(&zs);
    if (fail || write_chunk(f, "IEND", NULL, 0) != 0 || fflush(f) != 0)
        return ARMCTL_EIO;
    return ARMCTL_OK;
}

int armsim_png_write(const char *path, const unsigned char *rgb, int w, int h)
{
    FILE *f;
    int rc;

    assert(path != NULL && rgb != NULL);
    if (w <= 0 || h <= 0 || w > ARMSIM_PNG_MAXDIM || h > ARMSIM_PNG_MAXDIM)
        return ARMCTL_EINVAL;
    f = fopen(path, "wb");
    if (f == NULL)
        return ARMCTL_EIO;
    rc = armsim_png_write_stream(f, rgb, w, h);
    if (fclose(f) != 0 && rc == ARMCTL_OK)
        rc = ARMCTL_EIO;
    return rc;
}
