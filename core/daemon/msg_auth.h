/* msg_auth: optional authentication of armlcm messages (issue #21;
 * lcmtypes/README.md "Authentication").
 *
 * Every authenticated type (state, command, target, path_request, gains,
 * control, obstacles, hand, sim_command, status) ends with
 *   int64_t auth_sender; int64_t auth_counter; byte mac[32];
 * so these are the last ARMCTL_AUTH_TAIL bytes of its encoding, big-endian.
 * Signing and verifying therefore work on the encoded buffer alone: a sender
 * encodes (auth fields 0), then armctl_auth_sign() fills the tail in place; a
 * receiver calls armctl_auth_verify() on the raw buffer before decoding it.
 *
 *   mac = crypto_auth(key, channel || 0x00 || encoding with mac zeroed)
 *
 * (libsodium's crypto_auth = HMAC-SHA512-256, computed with its streaming
 * crypto_auth_hmacsha512256_* calls so the channel and buffer need not be
 * copied together; the tag is compared with crypto_verify_32, constant time,
 * which is what crypto_auth_verify does.) The channel name in the MAC makes a
 * message recorded on one channel or prefix worthless on any other.
 *
 * auth_sender: a random non-zero 64-bit id drawn with randombytes_buf when the
 * key is loaded (once per process start). auth_counter: max(previous + 1,
 * CLOCK_REALTIME microseconds), one counter per process over all channels,
 * so it starts at the wall clock and always grows. A receiver accepts a
 * message whose MAC is right, whose counter is within +-ARMCTL_AUTH_WINDOW_US
 * of its own CLOCK_REALTIME and greater than the last one it accepted from
 * that sender. Restarts need no stored state and a recorded message is
 * refused (same sender: counter not greater; after the window: too old).
 *
 * Per-sender last counters live in a fixed table of ARMCTL_AUTH_SENDERS
 * entries. A new sender takes a free entry, else one whose last counter is
 * older than the window (evicting it is safe: anything that sender could
 * replay is outside the window too). If every entry holds a sender seen
 * within the window, the new sender is refused (REASON_AUTH, fail closed)
 * until one ages out.
 *
 * Verification allocates nothing, does no I/O and keeps all its state in the
 * caller's armctl_auth (safe on the tick; tests/daemon/tick_alloc.c proves
 * it with the interposer). Loading the key is setup: before the first tick.
 * One armctl_auth per thread (nothing here locks). */
#ifndef ARMCTL_MSG_AUTH_H
#define ARMCTL_MSG_AUTH_H

#include <stddef.h>
#include <stdint.h>

#define ARMCTL_AUTH_KEYBYTES 32          /* crypto_auth_KEYBYTES: a key file holds exactly this */
#define ARMCTL_AUTH_MACBYTES 32          /* crypto_auth_BYTES */
#define ARMCTL_AUTH_TAIL 48              /* auth_sender + auth_counter + mac */
#define ARMCTL_AUTH_WINDOW_US 5000000    /* +-5 s of the receiver's CLOCK_REALTIME */
#define ARMCTL_AUTH_SENDERS 32           /* senders remembered at once */

typedef struct armctl_auth_seen {
    int64_t sender;                      /* 0 = free */
    int64_t last;                        /* last accepted counter */
} armctl_auth_seen;

typedef struct armctl_auth {
    int on;                              /* a key is loaded: sign and verify */
    unsigned char key[ARMCTL_AUTH_KEYBYTES];
    int64_t sender;                      /* this process's auth_sender */
    int64_t counter;                     /* the last auth_counter signed */
    armctl_auth_seen seen[ARMCTL_AUTH_SENDERS];
    int64_t accepted, rejected;          /* verify() outcomes since start */
} armctl_auth;

/* Authentication off: sign() leaves buffers alone, verify() accepts all. */
void armctl_auth_off(armctl_auth *a);

/* Read a key file (exactly ARMCTL_AUTH_KEYBYTES raw bytes, a regular file
 * with no group/other permission bits) and turn authentication on with a new
 * random sender id. ARMCTL_EIO (cannot open/read, or libsodium fails to
 * initialise), ARMCTL_EINVAL (not a regular file, or group/world accessible),
 * ARMCTL_ESIZE (wrong length); err names the file and the fault. a is off on failure. */
int armctl_auth_load_key(armctl_auth *a, const char *path, char *err, size_t errlen);

/* Turn authentication on with key[ARMCTL_AUTH_KEYBYTES] and sender id
 * `sender` (0: draw a random one). ARMCTL_EIO if libsodium cannot initialise. */
int armctl_auth_init(armctl_auth *a, const unsigned char key[], int64_t sender);

/* CLOCK_REALTIME in microseconds (the clock counters and windows use). */
int64_t armctl_auth_now_us(void);

/* Sign buf[0..len), an encoded authenticated type about to go out on
 * `channel`: write auth_sender, the next auth_counter (at wall time now_us)
 * and the MAC into its last ARMCTL_AUTH_TAIL bytes. No-op when off.
 * ARMCTL_ESIZE if len is too short to hold a fingerprint and the tail. */
int armctl_auth_sign(armctl_auth *a, const char *channel, void *buf, size_t len, int64_t now_us);

/* Verify buf[0..len) received on `channel` at receiver wall time now_us
 * (armctl_auth_now_us()): ARMCTL_OK (and the sender's last counter advances)
 * or ARMCTL_EDECODE with *reason ARMCTL_MSG_AUTH for a short buffer, a wrong
 * MAC, a counter outside the window or not above the sender's last, or a
 * full sender table. Always ARMCTL_OK when off. reason may be NULL. */
int armctl_auth_verify(armctl_auth *a, const char *channel, const void *buf, size_t len,
                       int64_t now_us, int *reason);

/* The MAC of buf[0..len) (len >= ARMCTL_AUTH_MACBYTES, asserted) on channel,
 * the last ARMCTL_AUTH_MACBYTES bytes read as zero, into mac[ARMCTL_AUTH_MACBYTES]. */
void armctl_auth_mac(const unsigned char key[], const char *channel, const void *buf, size_t len,
                     unsigned char mac[]);

#endif
