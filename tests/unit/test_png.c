/* Unit tests for sim/render/armsim_png: write images, read the file back,
 * check the signature, every chunk's CRC-32 (recomputed with zlib), the IHDR
 * fields, and that the inflated IDAT stream is exactly filter byte 0 + the
 * original pixels on every row. Also bad sizes and unwritable paths. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "armctl/status.h"
#include "armsim_png.h"

static unsigned long get_u32be(const unsigned char *p)
{
    return ((unsigned long)p[0] << 24) | ((unsigned long)p[1] << 16) |
           ((unsigned long)p[2] << 8) | (unsigned long)p[3];
}

/* Read a whole file into a malloc'd buffer. */
static unsigned char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    unsigned char *buf;
    long n;
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    n = ftell(f);
    assert_true(n > 0);
    rewind(f);
    buf = malloc((size_t)n);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    *len = (size_t)n;
    return buf;
}

/* Decode `png` (our subset: RGB8, filter 0) and compare with rgb; returns IDAT count. */
static int check_png(const unsigned char *png, size_t len, const unsigned char *rgb, int w, int h)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    size_t pos = 8, zlen = 0, rawlen = (size_t)h * ((size_t)w * 3 + 1);
    unsigned char *z = malloc(len), *raw = malloc(rawlen + 16);
    uLongf outlen = (uLongf)(rawlen + 16);
    int nidat = 0, seen_ihdr = 0, seen_iend = 0, y;

    assert_non_null(z);
    assert_non_null(raw);
    assert_true(len > 8);
    assert_memory_equal(png, sig, 8);
    while (pos + 12 <= len && !seen_iend) {
        unsigned long n = get_u32be(png + pos);
        const unsigned char *type = png + pos + 4, *data = png + pos + 8;
        unsigned long crc;
        assert_true(pos + 12 + n <= len);
        crc = crc32(crc32(0L, Z_NULL, 0), type, (uInt)(4 + n));
        assert_int_equal(crc, get_u32be(data + n));
        if (memcmp(type, "IHDR", 4) == 0) {
            assert_int_equal(seen_ihdr, 0);
            assert_int_equal(pos, 8);   /* IHDR comes first */
            assert_int_equal(n, 13);
            assert_int_equal(get_u32be(data), (unsigned long)w);
            assert_int_equal(get_u32be(data + 4), (unsigned long)h);
            assert_int_equal(data[8], 8);    /* bit depth */
            assert_int_equal(data[9], 2);    /* RGB */
            assert_int_equal(data[10], 0);
            assert_int_equal(data[11], 0);
            assert_int_equal(data[12], 0);
            seen_ihdr = 1;
        } else if (memcmp(type, "IDAT", 4) == 0) {
            assert_true(seen_ihdr);
            memcpy(z + zlen, data, n);
            zlen += n;
            ++nidat;
        } else if (memcmp(type, "IEND", 4) == 0) {
            assert_int_equal(n, 0);
            seen_iend = 1;
        } else {
            fail_msg("unexpected chunk %.4s", (const char *)type);
        }
        pos += 12 + n;
    }
    assert_true(seen_iend);
    assert_int_equal(pos, len);   /* nothing after IEND */
    assert_int_equal(uncompress(raw, &outlen, z, (uLong)zlen), Z_OK);
    assert_int_equal(outlen, rawlen);
    for (y = 0; y < h; ++y) {
        const unsigned char *row = raw + (size_t)y * ((size_t)w * 3 + 1);
        assert_int_equal(row[0], 0);   /* filter None */
        assert_memory_equal(row + 1, rgb + (size_t)y * (size_t)w * 3, (size_t)w * 3);
    }
    free(z);
    free(raw);
    return nidat;
}

static void tmp_path(char *buf, size_t n)
{
    int fd;
    snprintf(buf, n, "/tmp/armctl_test_png_XXXXXX");
    fd = mkstemp(buf);
    assert_true(fd >= 0);
    close(fd);
}

/* Write, read back and verify an image; returns the IDAT chunk count. */
static int roundtrip(const unsigned char *rgb, int w, int h)
{
    char path[64];
    size_t len;
    unsigned char *png;
    int nidat;
    tmp_path(path, sizeof path);
    assert_int_equal(armsim_png_write(path, rgb, w, h), ARMCTL_OK);
    png = slurp(path, &len);
    nidat = check_png(png, len, rgb, w, h);
    free(png);
    unlink(path);
    return nidat;
}

static void test_small_gradient(void **state)
{
    enum { W = 7, H = 5 };
    unsigned char rgb[H * W * 3];
    int x, y;
    (void)state;
    for (y = 0; y < H; ++y)
        for (x = 0; x < W; ++x) {
            rgb[(y * W + x) * 3 + 0] = (unsigned char)(x * 36);
            rgb[(y * W + x) * 3 + 1] = (unsigned char)(y * 60);
            rgb[(y * W + x) * 3 + 2] = (unsigned char)(255 - x * y);
        }
    assert_int_equal(roundtrip(rgb, W, H), 1);
}

static void test_one_pixel(void **state)
{
    const unsigned char rgb[3] = {255, 0, 128};
    (void)state;
    assert_int_equal(roundtrip(rgb, 1, 1), 1);
}

/* Incompressible noise larger than one 16 KiB IDAT: several chunks, all valid. */
static void test_noise_many_idat(void **state)
{
    enum { W = 301, H = 203 };
    unsigned char *rgb = malloc(W * H * 3);
    unsigned long s = 12345u;
    size_t i;
    (void)state;
    assert_non_null(rgb);
    for (i = 0; i < (size_t)W * H * 3; ++i) {
        s = s * 1103515245u + 12345u;
        rgb[i] = (unsigned char)(s >> 16);
    }
    assert_true(roundtrip(rgb, W, H) > 5);   /* ~183 KB raw -> > 11 chunks */
    free(rgb);
}

static void test_bad_sizes(void **state)
{
    const unsigned char rgb[3] = {0, 0, 0};
    char path[64];
    (void)state;
    tmp_path(path, sizeof path);
    assert_int_equal(armsim_png_write(path, rgb, 0, 1), ARMCTL_EINVAL);
    assert_int_equal(armsim_png_write(path, rgb, 1, -3), ARMCTL_EINVAL);
    assert_int_equal(armsim_png_write(path, rgb, ARMSIM_PNG_MAXDIM + 1, 1), ARMCTL_EINVAL);
    unlink(path);
}

static void test_unwritable_path(void **state)
{
    const unsigned char rgb[3] = {0, 0, 0};
    (void)state;
    assert_int_equal(armsim_png_write("/nonexistent-dir/x.png", rgb, 1, 1), ARMCTL_EIO);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_gradient),
        cmocka_unit_test(test_one_pixel),
        cmocka_unit_test(test_noise_many_idat),
        cmocka_unit_test(test_bad_sizes),
        cmocka_unit_test(test_unwritable_path),
    };
    return cmocka_run_group_tests_name("png", tests, NULL, NULL);
}
