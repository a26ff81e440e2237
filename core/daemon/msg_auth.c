/* msg_auth: message authentication (see msg_auth.h for the protocol).
 * The cryptography is libsodium's; this file only frames what is signed and
 * keeps the per-sender counters. */
#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <sodium.h>

#include "armctl/status.h"
#include "msg_auth.h"
#include "msg_check.h"

/* An encoding shorter than this cannot be an authenticated type. */
#define MIN_LEN (8 + ARMCTL_AUTH_TAIL)

/* Compile-time checks (C99 has no _Static_assert): the sizes are crypto_auth's,
 * and crypto_auth is the HMAC-SHA512-256 whose streaming calls are used below. */
typedef char armctl_auth_check_key[ARMCTL_AUTH_KEYBYTES == crypto_auth_KEYBYTES ? 1 : -1];
typedef char armctl_auth_check_mac[ARMCTL_AUTH_MACBYTES == crypto_auth_BYTES ? 1 : -1];
typedef char armctl_auth_check_prim[crypto_auth_BYTES == crypto_auth_hmacsha512256_BYTES &&
                                    crypto_auth_KEYBYTES == crypto_auth_hmacsha512256_KEYBYTES ? 1 : -1];

static void put_be64(unsigned char *p, int64_t v)
{
    uint64_t u = (uint64_t)v;
    for (int i = 7; i >= 0; i--) {
        p[i] = (unsigned char)(u & 0xff);
        u >>= 8;
    }
}

static int64_t get_be64(const unsigned char *p)
{
    uint64_t u = 0;
    for (int i = 0; i < 8; i++)
        u = (u << 8) | p[i];
    return (int64_t)u;
}

void armctl_auth_off(armctl_auth *a)
{
    sodium_memzero(a, sizeof *a);
}

int armctl_auth_init(armctl_auth *a, const unsigned char key[], int64_t sender)
{
    armctl_auth_off(a);
    if (sodium_init() < 0)
        return ARMCTL_EIO;
    memcpy(a->key, key, ARMCTL_AUTH_KEYBYTES);
    while (sender == 0)   /* 0 means "no sender" on the wire */
        randombytes_buf(&sender, sizeof sender);
    a->sender = sender;
    a->on = 1;
    return ARMCTL_OK;
}

int armctl_auth_load_key(armctl_auth *a, const char *path, char *err, size_t errlen)
{
    unsigned char key[ARMCTL_AUTH_KEYBYTES + 1];   /* one more: detect a longer file */
    struct stat st;
    ssize_t got = 0;
    int fd, rc;
    armctl_auth_off(a);
    fd = open(path, O_RDONLY | O_NOCTTY);
    if (fd < 0) {
        snprintf(err, errlen, "key file %s: cannot open: %s", path, strerror(errno));
        return ARMCTL_EIO;
    }
    /* fstat on the descriptor we read: the file checked is the file used */
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "key file %s: not a regular file", path);
        close(fd);
        return ARMCTL_EINVAL;
    }
    if (st.st_mode & (S_IRWXG | S_IRWXO)) {
        snprintf(err, errlen, "key file %s: mode %04o gives group/other access; "
                 "refused (chmod 600 %s)", path, (unsigned)(st.st_mode & 07777), path);
        close(fd);
        return ARMCTL_EINVAL;
    }
    while ((size_t)got < sizeof key) {
        ssize_t r = read(fd, key + got, sizeof key - (size_t)got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            snprintf(err, errlen, "key file %s: read failed: %s", path, strerror(errno));
            close(fd);
            sodium_memzero(key, sizeof key);
            return ARMCTL_EIO;
        }
        if (r == 0)
            break;
        got += r;
    }
    close(fd);
    if (got != ARMCTL_AUTH_KEYBYTES) {
        snprintf(err, errlen, "key file %s: %s%ld bytes, need exactly %d raw bytes "
                 "(e.g. head -c %d /dev/urandom > %s; chmod 600 %s)", path,
                 got > ARMCTL_AUTH_KEYBYTES ? "more than " : "", (long)(got > ARMCTL_AUTH_KEYBYTES ? ARMCTL_AUTH_KEYBYTES : got),
                 ARMCTL_AUTH_KEYBYTES, ARMCTL_AUTH_KEYBYTES, path, path);
        sodium_memzero(key, sizeof key);
        return ARMCTL_ESIZE;
    }
    rc = armctl_auth_init(a, key, 0);
    sodium_memzero(key, sizeof key);
    if (rc != ARMCTL_OK)
        snprintf(err, errlen, "key file %s: libsodium failed to initialise", path);
    return rc;
}

int64_t armctl_auth_now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

void armctl_auth_mac(const unsigned char key[], const char *channel, const void *buf, size_t len,
                     unsigned char mac[])
{
    static const unsigned char zeros[ARMCTL_AUTH_MACBYTES];   /* const: not mutable state */
    const unsigned char sep = 0;
    crypto_auth_hmacsha512256_state st;
    assert(len >= ARMCTL_AUTH_MACBYTES);
    crypto_auth_hmacsha512256_init(&st, key, ARMCTL_AUTH_KEYBYTES);
    crypto_auth_hmacsha512256_update(&st, (const unsigned char *)channel, strlen(channel));
    crypto_auth_hmacsha512256_update(&st, &sep, 1);
    crypto_auth_hmacsha512256_update(&st, buf, len - ARMCTL_AUTH_MACBYTES);
    crypto_auth_hmacsha512256_update(&st, zeros, sizeof zeros);
    crypto_auth_hmacsha512256_final(&st, mac);
    sodium_memzero(&st, sizeof st);
}

int armctl_auth_sign(armctl_auth *a, const char *channel, void *buf, size_t len, int64_t now_us)
{
    unsigned char *tail;
    if (!a->on)
        return ARMCTL_OK;
    if (len < MIN_LEN)
        return ARMCTL_ESIZE;
    tail = (unsigned char *)buf + len - ARMCTL_AUTH_TAIL;
    a->counter = now_us > a->counter ? now_us : a->counter + 1;
    put_be64(tail, a->sender);
    put_be64(tail + 8, a->counter);
    armctl_auth_mac(a->key, channel, buf, len, tail + 16);
    return ARMCTL_OK;
}

/* The table entry for sender, a free / aged-out one for a new sender, or NULL (full). */
static armctl_auth_seen *entry_for(armctl_auth *a, int64_t sender, int64_t now_us)
{
    armctl_auth_seen *spare = NULL;
    for (int i = 0; i < ARMCTL_AUTH_SENDERS; i++) {
        armctl_auth_seen *e = &a->seen[i];
        if (e->sender == sender)
            return e;
        if (!spare && (e->sender == 0 || e->last < now_us - ARMCTL_AUTH_WINDOW_US))
            spare = e;
    }
    return spare;
}

static int refuse(armctl_auth *a, int *reason)
{
    a->rejected++;
    if (reason)
        *reason = ARMCTL_MSG_AUTH;
    return ARMCTL_EDECODE;
}

int armctl_auth_verify(armctl_auth *a, const char *channel, const void *buf, size_t len,
                       int64_t now_us, int *reason)
{
    const unsigned char *tail;
    unsigned char mac[ARMCTL_AUTH_MACBYTES];
    int64_t sender, counter;
    armctl_auth_seen *e;
    if (reason)
        *reason = ARMCTL_MSG_OK;
    if (!a->on)
        return ARMCTL_OK;
    if (len < MIN_LEN)
        return refuse(a, reason);
    tail = (const unsigned char *)buf + len - ARMCTL_AUTH_TAIL;
    armctl_auth_mac(a->key, channel, buf, len, mac);
    if (crypto_verify_32(mac, tail + 16) != 0)
        return refuse(a, reason);
    /* only now are sender and counter the key holder's */
    sender = get_be64(tail);
    counter = get_be64(tail + 8);
    if (sender == 0 || counter < now_us - ARMCTL_AUTH_WINDOW_US || counter > now_us + ARMCTL_AUTH_WINDOW_US)
        return refuse(a, reason);
    e = entry_for(a, sender, now_us);
    if (!e || (e->sender == sender && counter <= e->last))
        return refuse(a, reason);
    e->sender = sender;
    e->last = counter;
    a->accepted++;
    return ARMCTL_OK;
}
