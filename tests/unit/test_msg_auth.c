/* test_msg_auth: core/daemon/msg_auth (lcmtypes/README.md "Authentication").
 *
 * The MAC is checked against a known-answer vector computed independently
 * (Python's hmac with SHA-512 truncated to 32 bytes, which is what
 * HMAC-SHA512-256 is; tests/python/test_auth_interop.py checks the same vector
 * through armctl.auth) and against libsodium's one-shot crypto_auth over the
 * concatenated bytes. Then: round trips on real encodings, every way to fail
 * (no MAC, forged, tampered, other channel, replay, window, full table),
 * the table's eviction rule, key-file refusal, and zero allocations in
 * sign/verify (libsodium is linked statically here so --wrap sees it). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include <sodium.h>

#include "alloc_count.h"
#include "msg_auth.h"
#include "msg_decode.h"

#define T0 1765790000000000LL   /* a CLOCK_REALTIME in us (2025-12-15) */

static unsigned char key[ARMCTL_AUTH_KEYBYTES];

static int setup(void **state)
{
    (void)state;
    for (int i = 0; i < ARMCTL_AUTH_KEYBYTES; i++)
        key[i] = (unsigned char)i;
    return 0;
}

static int encode_state(unsigned char *buf, int cap, int64_t seq)
{
    armlcm_state_t s;
    memset(&s, 0, sizeof s);
    s.seq = seq;
    s.utime = 1000 * seq;
    s.n = 6;
    for (int i = 0; i < 6; i++)
        s.q[i] = 0.1 * i;
    return armlcm_state_t_encode(buf, 0, cap, &s);
}

static void test_known_answer(void **state)
{
    /* 8 "fingerprint" bytes 0..7, 40 body bytes 100..139, then the tail */
    static const unsigned char want[32] = {
        0x8e, 0x3a, 0x9d, 0x72, 0x05, 0x8a, 0x1a, 0x2f, 0xfd, 0x91, 0x27, 0xe0, 0x0b, 0x70, 0x96, 0xda,
        0xbd, 0xb8, 0x35, 0x48, 0x27, 0x00, 0x3b, 0xb8, 0xeb, 0xe9, 0xc4, 0x1d, 0xca, 0x11, 0x14, 0x58 };
    unsigned char buf[96], cat[128], one[32];
    armctl_auth a;
    size_t len = 8 + 40 + ARMCTL_AUTH_TAIL, n = 0;
    (void)state;
    memset(buf, 0, sizeof buf);
    for (int i = 0; i < 8; i++)
        buf[i] = (unsigned char)i;
    for (int i = 0; i < 40; i++)
        buf[8 + i] = (unsigned char)(100 + i);
    assert_int_equal(armctl_auth_init(&a, key, 0x0123456789abcdefLL), ARMCTL_OK);
    assert_int_equal(armctl_auth_sign(&a, "UR5_STATE", buf, len, T0), ARMCTL_OK);
    assert_memory_equal(buf + 48, "\x01\x23\x45\x67\x89\xab\xcd\xef", 8);
    assert_memory_equal(buf + 56, "\x00\x06\x45\xfa\x05\xb2\xac\x00", 8);   /* T0 big-endian */
    assert_memory_equal(buf + 64, want, 32);
    /* libsodium's one-shot crypto_auth over channel || 0 || buffer with mac zeroed */
    memcpy(cat, "UR5_STATE", 9);
    n = 9;
    cat[n++] = 0;
    memcpy(cat + n, buf, len - 32);
    n += len - 32;
    memset(cat + n, 0, 32);
    n += 32;
    crypto_auth(one, cat, n, key);
    assert_memory_equal(one, want, 32);
    assert_int_equal(crypto_auth_verify(buf + 64, cat, n, key), 0);
}

static void test_round_trip_and_counter(void **state)
{
    unsigned char buf[1024];
    armctl_auth tx, rx;
    armlcm_state_t s;
    int len = encode_state(buf, sizeof buf, 7), reason = -1;
    (void)state;
    assert_true(len > 0);
    armctl_auth_init(&tx, key, 0);
    armctl_auth_init(&rx, key, 0);
    assert_true(tx.sender != 0 && tx.sender != rx.sender);   /* random, per init */
    assert_int_equal(armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0), ARMCTL_OK);
    assert_int_equal(armctl_auth_verify(&rx, "A_STATE", buf, (size_t)len, T0 + 10, &reason), ARMCTL_OK);
    assert_int_equal(reason, ARMCTL_MSG_OK);
    /* the signed buffer still decodes, with the tail in the fields */
    assert_int_equal(armctl_msg_decode_state(buf, (size_t)len, &s, NULL), ARMCTL_OK);
    assert_true(s.auth_sender == tx.sender && s.auth_counter == T0 && s.seq == 7);
    /* the counter grows by 1 when the clock does not (or goes back) */
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0);
    assert_int_equal(tx.counter, T0 + 1);
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0 - 100);
    assert_int_equal(tx.counter, T0 + 2);
    assert_int_equal(armctl_auth_verify(&rx, "A_STATE", buf, (size_t)len, T0, NULL), ARMCTL_OK);
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0 + 5000);
    assert_int_equal(tx.counter, T0 + 5000);
    assert_int_equal(armctl_auth_verify(&rx, "A_STATE", buf, (size_t)len, T0, NULL), ARMCTL_OK);
    assert_int_equal(rx.accepted, 3);
    assert_int_equal(rx.rejected, 0);
}

static void expect_auth_reject(armctl_auth *rx, const char *ch, const void *buf, size_t len, int64_t now)
{
    int reason = 0;
    int64_t r0 = rx->rejected;
    assert_int_equal(armctl_auth_verify(rx, ch, buf, len, now, &reason), ARMCTL_EDECODE);
    assert_int_equal(reason, ARMCTL_MSG_AUTH);
    assert_int_equal(rx->rejected, r0 + 1);
}

static void test_rejections(void **state)
{
    unsigned char buf[1024], copy[1024];
    armctl_auth tx, rx, other;
    unsigned char key2[ARMCTL_AUTH_KEYBYTES];
    int len = encode_state(buf, sizeof buf, 1);
    (void)state;
    armctl_auth_init(&tx, key, 0);
    armctl_auth_init(&rx, key, 0);
    /* unauthenticated: the tail is zero */
    expect_auth_reject(&rx, "A_STATE", buf, (size_t)len, T0);
    /* a sender with another key */
    memcpy(key2, key, sizeof key2);
    key2[0] ^= 1;
    armctl_auth_init(&other, key2, 0);
    armctl_auth_sign(&other, "A_STATE", buf, (size_t)len, T0);
    expect_auth_reject(&rx, "A_STATE", buf, (size_t)len, T0);
    /* a good one, then every single-byte change of it (body, sender, counter, mac) fails */
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0);
    memcpy(copy, buf, (size_t)len);
    for (int i = 0; i < len; i += (i < len - 64 ? 37 : 1)) {
        copy[i] ^= 0x40;
        expect_auth_reject(&rx, "A_STATE", copy, (size_t)len, T0);
        copy[i] ^= 0x40;
    }
    /* another channel (another prefix or kind), a short buffer, a truncated one */
    expect_auth_reject(&rx, "B_STATE", buf, (size_t)len, T0);
    expect_auth_reject(&rx, "A_STATEX", buf, (size_t)len, T0);
    expect_auth_reject(&rx, "A_STATE", buf, 8 + ARMCTL_AUTH_TAIL - 1, T0);
    expect_auth_reject(&rx, "A_STATE", buf, (size_t)len - 1, T0);
    /* now it is accepted once, and its replay is not */
    assert_int_equal(armctl_auth_verify(&rx, "A_STATE", buf, (size_t)len, T0, NULL), ARMCTL_OK);
    expect_auth_reject(&rx, "A_STATE", buf, (size_t)len, T0);
    expect_auth_reject(&rx, "A_STATE", buf, (size_t)len, T0 + 1000);
    /* a recorded message replayed to a fresh receiver after the window */
    armctl_auth_init(&other, key, 0);
    expect_auth_reject(&other, "A_STATE", buf, (size_t)len, T0 + ARMCTL_AUTH_WINDOW_US + 1);
    /* a counter too far ahead of the receiver's clock */
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0 + ARMCTL_AUTH_WINDOW_US + 2);
    expect_auth_reject(&other, "A_STATE", buf, (size_t)len, T0);
    /* the window edge is inclusive */
    assert_int_equal(armctl_auth_verify(&other, "A_STATE", buf, (size_t)len, T0 + 2, NULL), ARMCTL_OK);
}

static void test_sender_table(void **state)
{
    unsigned char buf[1024];
    armctl_auth tx, rx;
    int len = encode_state(buf, sizeof buf, 1);
    (void)state;
    armctl_auth_init(&rx, key, 0);
    /* fill the table with distinct senders at T0 */
    for (int k = 0; k < ARMCTL_AUTH_SENDERS; k++) {
        armctl_auth_init(&tx, key, 1000 + k);
        armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0);
        assert_int_equal(armctl_auth_verify(&rx, "A_STATE", buf, (size_t)len, T0, NULL), ARMCTL_OK);
    }
    /* full of senders active within the window: a new sender is refused */
    armctl_auth_init(&tx, key, 5000);
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0 + 1);
    expect_auth_reject(&rx, "A_STATE", buf, (size_t)len, T0 + 1);
    /* a known sender still gets through */
    armctl_auth_init(&tx, key, 1003);
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0 + 2000000);
    assert_int_equal(armctl_auth_verify(&rx, "A_STATE", buf, (size_t)len, T0 + 2000000, NULL), ARMCTL_OK);
    /* once the others age out of the window, a new sender takes one of their entries */
    armctl_auth_init(&tx, key, 5000);
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0 + ARMCTL_AUTH_WINDOW_US + 10);
    assert_int_equal(armctl_auth_verify(&rx, "A_STATE", buf, (size_t)len, T0 + ARMCTL_AUTH_WINDOW_US + 10, NULL),
                     ARMCTL_OK);
    /* and sender 1003 (recent, not evicted) is still remembered: its old counter is a replay */
    armctl_auth_init(&tx, key, 1003);
    armctl_auth_sign(&tx, "A_STATE", buf, (size_t)len, T0 + 1999999);
    expect_auth_reject(&rx, "A_STATE", buf, (size_t)len, T0 + ARMCTL_AUTH_WINDOW_US + 10);
}

static void test_off(void **state)
{
    unsigned char buf[1024], copy[1024];
    armctl_auth a;
    int len = encode_state(buf, sizeof buf, 1), reason = -1;
    (void)state;
    armctl_auth_off(&a);
    memcpy(copy, buf, (size_t)len);
    assert_int_equal(armctl_auth_sign(&a, "A_STATE", buf, (size_t)len, T0), ARMCTL_OK);
    assert_memory_equal(buf, copy, (size_t)len);   /* nothing written without a key */
    assert_int_equal(armctl_auth_verify(&a, "A_STATE", buf, 3, T0, &reason), ARMCTL_OK);
    assert_int_equal(reason, ARMCTL_MSG_OK);
}

static void write_file(const char *path, const void *data, size_t n, mode_t mode)
{
    FILE *f;
    unlink(path);
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    fclose(f);
    assert_int_equal(chmod(path, mode), 0);
}

static void test_key_file(void **state)
{
    char dir[] = "/tmp/test_msg_auth.XXXXXX", path[256], err[512];
    unsigned char big[40];
    armctl_auth a;
    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/key", dir);
    memset(big, 7, sizeof big);
    write_file(path, key, sizeof key, 0600);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_OK);
    assert_true(a.on && a.sender != 0);
    assert_memory_equal(a.key, key, sizeof key);
    write_file(path, key, sizeof key, 0400);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_OK);
    /* group or world access: refused, with the file and the fix named */
    write_file(path, key, sizeof key, 0640);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_EINVAL);
    assert_false(a.on);
    assert_non_null(strstr(err, path));
    assert_non_null(strstr(err, "0640"));
    assert_non_null(strstr(err, "chmod 600"));
    write_file(path, key, sizeof key, 0604);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_EINVAL);
    write_file(path, key, sizeof key, 0620);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_EINVAL);
    /* wrong sizes */
    write_file(path, key, 31, 0600);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_ESIZE);
    assert_non_null(strstr(err, "31 bytes"));
    assert_false(a.on);
    write_file(path, big, sizeof big, 0600);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_ESIZE);
    assert_non_null(strstr(err, "more than 32"));
    write_file(path, key, 0, 0600);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_ESIZE);
    /* missing, and a directory */
    unlink(path);
    assert_int_equal(armctl_auth_load_key(&a, path, err, sizeof err), ARMCTL_EIO);
    assert_non_null(strstr(err, path));
    assert_int_equal(chmod(dir, 0700), 0);
    assert_int_equal(armctl_auth_load_key(&a, dir, err, sizeof err), ARMCTL_EINVAL);
    assert_non_null(strstr(err, "not a regular file"));
    rmdir(dir);
}

static void test_no_allocation(void **state)
{
    unsigned char buf[4096];
    armctl_auth tx, rx;
    armlcm_status_t st;
    int len;
    long allocs;
    (void)state;
    memset(&st, 0, sizeof st);
    len = armlcm_status_t_encode(buf, 0, sizeof buf, &st);
    armctl_auth_init(&tx, key, 0);
    armctl_auth_init(&rx, key, 0);
    alloc_count_reset();
    for (int k = 0; k < 1000; k++) {
        int64_t now = armctl_auth_now_us();
        assert_int_equal(armctl_auth_sign(&tx, "X_STATUS", buf, (size_t)len, now), ARMCTL_OK);
        assert_int_equal(armctl_auth_verify(&rx, "X_STATUS", buf, (size_t)len, now, NULL), ARMCTL_OK);
        buf[len - 1] ^= 1;   /* and the failing path */
        assert_int_equal(armctl_auth_verify(&rx, "X_STATUS", buf, (size_t)len, now, NULL), ARMCTL_EDECODE);
    }
    allocs = alloc_count();
    assert_int_equal(allocs, 0);
    assert_int_equal(rx.accepted, 1000);
    assert_int_equal(rx.rejected, 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_answer),
        cmocka_unit_test(test_round_trip_and_counter),
        cmocka_unit_test(test_rejections),
        cmocka_unit_test(test_sender_table),
        cmocka_unit_test(test_off),
        cmocka_unit_test(test_key_file),
        cmocka_unit_test(test_no_allocation),
    };
    return cmocka_run_group_tests_name("msg_auth", tests, setup, NULL);
}
