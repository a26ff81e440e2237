/* libkinova_sim.so: the vendor's five RS-485 functions, forwarding over a
 * UNIX SOCK_SEQPACKET socket ($KINOVA_SIM_SOCKET, default
 * /tmp/kinova_sim.sock) to the simulated arm process (kinova_simd).
 *
 * Like the vendor library: every function returns 1 (NO_ERROR_KINOVA) on
 * success, messages are 20 bytes and travel at most 3 per packet, RS485_Read
 * never waits (it returns what has become readable: a short read is
 * normal), RS485_Write returns once the arm accepted the packets (a stalled
 * bus makes it slow).
 *
 * The vendor ABI has no handle, so the connection and the queue of readable
 * replies are process-global here, as they are in the vendor's library. */
#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>
#include "kinova_abi.h"

#define VIS __attribute__((visibility("default")))
#define QCAP 256
#define ACK_TIMEOUT_MS 2000

static int g_fd = -1;
static RS485_Message g_q[QCAP];    /* replies received, not yet read */
static int g_qhead, g_qlen;

static void enqueue(const ksim_pkt *p)
{
    for (uint32_t i = 0; i < p->n && i < KSIM_MSG_MAX_PER_PACKET; i++) {
        if (g_qlen == QCAP) {      /* a reader that never reads: drop the oldest */
            g_qhead = (g_qhead + 1) % QCAP;
            g_qlen--;
        }
        g_q[(g_qhead + g_qlen) % QCAP] = p->m[i];
        g_qlen++;
    }
}

/* Receive one packet: wait up to timeout_ms (0: poll). 1 got, 0 none, -1 dead. */
static int recv_one(ksim_pkt *p, int timeout_ms)
{
    struct pollfd pf = { g_fd, POLLIN, 0 };
    ssize_t n;
    int r = poll(&pf, 1, timeout_ms);
    if (r < 0)
        return errno == EINTR ? 0 : -1;
    if (r == 0)
        return 0;
    n = recv(g_fd, p, sizeof *p, MSG_DONTWAIT);
    if (n == 0)
        return -1;
    if (n < 0)
        return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
    return n >= KSIM_PKT_HEAD ? 1 : 0;
}

/* Send a packet and wait for its ACK (replies arriving meanwhile are queued). */
static int send_wait_ack(ksim_pkt *p, uint32_t *acked)
{
    size_t len = KSIM_PKT_HEAD + sizeof(RS485_Message) * p->n;
    int waited = 0;
    if (send(g_fd, p, len, MSG_NOSIGNAL) != (ssize_t)len)
        return -1;
    while (waited < ACK_TIMEOUT_MS) {
        ksim_pkt in;
        int r = recv_one(&in, 10);
        if (r < 0)
            return -1;
        if (r == 0) {
            waited += 10;
            continue;
        }
        if (in.type == KSIM_PKT_ACK) {
            if (acked)
                *acked = in.n;
            return 0;
        }
        if (in.type == KSIM_PKT_REPLY)
            enqueue(&in);
    }
    return -1;
}

VIS int InitCommunication(void)
{
    struct sockaddr_un a;
    const char *path = getenv(KSIM_SOCKET_ENV);
    if (!path || !*path)
        path = KSIM_SOCKET_DEFAULT;
    if (g_fd >= 0)
        return KSIM_NO_ERROR_KINOVA;
    if (strlen(path) >= sizeof a.sun_path)
        return KSIM_ERROR_NO_DEVICE_FOUND;
    g_fd = socket(AF_UNIX, SOCK_SEQPACKET, 0);
    if (g_fd < 0)
        return KSIM_ERROR_NO_DEVICE_FOUND;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    strcpy(a.sun_path, path);
    if (connect(g_fd, (struct sockaddr *)&a, sizeof a) != 0) {
        close(g_fd);
        g_fd = -1;
        return KSIM_ERROR_NO_DEVICE_FOUND;
    }
    g_qhead = g_qlen = 0;
    return KSIM_NO_ERROR_KINOVA;
}

VIS int CloseCommunication(void)
{
    if (g_fd >= 0)
        close(g_fd);
    g_fd = -1;
    g_qhead = g_qlen = 0;
    return KSIM_NO_ERROR_KINOVA;
}

VIS int RS485_Activate(void)
{
    ksim_pkt p;
    if (g_fd < 0)
        return KSIM_ERROR_NOT_INITIALIZED;
    memset(&p, 0, sizeof p);
    p.type = KSIM_PKT_ACTIVATE;
    return send_wait_ack(&p, NULL) == 0 ? KSIM_NO_ERROR_KINOVA : KSIM_ERROR_SENDPACKET_UNKNOWN;
}

VIS int RS485_Write(RS485_Message *PackagesOut, int QtyToSend, int *QtySent)
{
    int sent = 0;
    int64_t t_call;
    if (QtySent)
        *QtySent = 0;
    if (g_fd < 0)
        return KSIM_ERROR_NOT_INITIALIZED;
    if (!PackagesOut || QtyToSend < 0)
        return KSIM_ERROR_SENDPACKET_UNKNOWN;
    {
        struct timespec ts;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        t_call = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
    }
    while (sent < QtyToSend) {
        ksim_pkt p;
        uint32_t acked = 0;
        int n = QtyToSend - sent;
        if (n > KSIM_MSG_MAX_PER_PACKET)
            n = KSIM_MSG_MAX_PER_PACKET;
        memset(&p, 0, sizeof p);
        p.type = KSIM_PKT_WRITE;
        p.n = (uint32_t)n;
        p.t_us = t_call;
        memcpy(p.m, PackagesOut + sent, sizeof(RS485_Message) * (size_t)n);
        if (send_wait_ack(&p, &acked) != 0)
            return KSIM_ERROR_SENDPACKET_UNKNOWN;
        sent += (int)acked;
        if (QtySent)
            *QtySent = sent;
        if ((int)acked < n)
            break;
    }
    return KSIM_NO_ERROR_KINOVA;
}

VIS int RS485_Read(RS485_Message *PackagesIn, int QuantityWanted, int *ReceivedQtyIn)
{
    ksim_pkt p;
    int r, k = 0;
    if (ReceivedQtyIn)
        *ReceivedQtyIn = 0;
    if (g_fd < 0)
        return KSIM_ERROR_NOT_INITIALIZED;
    if (!PackagesIn || QuantityWanted < 0)
        return KSIM_ERROR_SENDPACKET_UNKNOWN;
    while ((r = recv_one(&p, 0)) > 0)
        if (p.type == KSIM_PKT_REPLY)
            enqueue(&p);
    if (r < 0 && g_qlen == 0)
        return KSIM_ERROR_SENDPACKET_UNKNOWN;   /* the arm process is gone */
    while (k < QuantityWanted && g_qlen > 0) {
        PackagesIn[k++] = g_q[g_qhead];
        g_qhead = (g_qhead + 1) % QCAP;
        g_qlen--;
    }
    if (ReceivedQtyIn)
        *ReceivedQtyIn = k;
    return KSIM_NO_ERROR_KINOVA;
}
