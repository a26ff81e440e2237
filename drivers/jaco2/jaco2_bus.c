/* jaco2_bus: vendor library loading and bus exchanges (see jaco2_bus.h). */
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include "jaco2_bus.h"

const char *j2_strerror(int status)
{
    switch (status) {
    case J2_OK: return "ok";
    case J2_EDLOPEN: return "cannot load the vendor library";
    case J2_EDLSYM: return "vendor function missing";
    case J2_EINIT: return "communication init failed";
    case J2_EIO: return "bus read/write failed";
    case J2_ENOREPLY: return "a joint did not answer";
    case J2_EREFUSED: return "a joint refused torque mode";
    case J2_ESIGN: return "measured torque sign check failed";
    case J2_ESTOP: return "interrupted";
    default: return "unknown status";
    }
}

int64_t j2_now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

void j2_sleep_until_us(int64_t t_us)
{
    struct timespec ts;
    ts.tv_sec = (time_t)(t_us / 1000000);
    ts.tv_nsec = (long)(t_us % 1000000) * 1000;
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
        ;   /* a signal only sets a flag; the caller looks at it after the exchange */
}

int j2_bus_open(j2_bus *b, const char *path, int64_t latency_us, int64_t timeout_us,
                char *err, size_t errlen)
{
    static const char *const names[5] = { "InitCommunication", "CloseCommunication", "RS485_Activate",
                                          "RS485_Read", "RS485_Write" };
    void *sym[5];
    char missing[160] = "";
    memset(b, 0, sizeof *b);
    b->latency_us = latency_us;
    b->timeout_us = timeout_us;
    if (!path || !*path) {
        snprintf(err, errlen, "no vendor library given (--sdk PATH, --sim-sdk PATH or "
                 "$ARMCTL_KINOVA_SDK; the working directory is never searched)");
        return J2_EDLOPEN;
    }
    if (!strchr(path, '/')) {
        /* dlopen would search the library path for a bare name; say what we mean */
        snprintf(err, errlen, "vendor library '%s': give a path (e.g. ./%s), not a bare name", path, path);
        return J2_EDLOPEN;
    }
    dlerror();
    b->dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!b->dl) {
        const char *e = dlerror();
        snprintf(err, errlen, "cannot load the vendor library %s: %s", path, e ? e : "?");
        return J2_EDLOPEN;
    }
    for (int i = 0; i < 5; i++) {
        sym[i] = dlsym(b->dl, names[i]);
        if (!sym[i]) {
            size_t k = strlen(missing);
            snprintf(missing + k, sizeof missing - k, "%s%s", k ? ", " : "", names[i]);
        }
    }
    if (missing[0]) {
        snprintf(err, errlen, "the vendor library %s lacks %s (is it Kinova.API.CommLayerUbuntu.so?)",
                 path, missing);
        dlclose(b->dl);
        b->dl = NULL;
        return J2_EDLSYM;
    }
    /* POSIX dlsym returns object pointers; converting to function pointers
     * goes through memcpy (a cast is not ISO C) */
    memcpy(&b->init, &sym[0], sizeof b->init);
    memcpy(&b->close, &sym[1], sizeof b->close);
    memcpy(&b->activate, &sym[2], sizeof b->activate);
    memcpy(&b->read, &sym[3], sizeof b->read);
    memcpy(&b->write, &sym[4], sizeof b->write);
    return J2_OK;
}

int j2_bus_connect(j2_bus *b, char *err, size_t errlen)
{
    int r = b->init();
    if (r != J2_NO_ERROR_KINOVA) {
        snprintf(err, errlen, "InitCommunication returned %d (expected %d): is the arm on and "
                 "its USB cable connected?", r, J2_NO_ERROR_KINOVA);
        return J2_EINIT;
    }
    b->connected = 1;
    r = b->activate();
    if (r != J2_NO_ERROR_KINOVA) {
        snprintf(err, errlen, "RS485_Activate returned %d (expected %d)", r, J2_NO_ERROR_KINOVA);
        return J2_EINIT;
    }
    return J2_OK;
}

void j2_bus_close(j2_bus *b)
{
    if (b->connected && b->close)
        b->close();
    b->connected = 0;
    if (b->dl)
        dlclose(b->dl);
    b->dl = NULL;
}

/* Everything the asked addresses owe has arrived. */
static int complete(const j2_replies *r, unsigned ask_mask)
{
    for (int i = 0; i < J2_NJOINTS; i++)
        if ((ask_mask >> i & 1u) && !r->joint[i].got)
            return 0;
    for (int k = 0; k < J2_NFINGERS; k++)
        if ((ask_mask >> (J2_NJOINTS + k) & 1u) && !r->finger[k].got)
            return 0;
    return 1;
}

int j2_bus_exchange(j2_bus *b, const j2_msg *out, int n, unsigned awaited, unsigned finger_awaited,
                    unsigned ask_mask, j2_replies *r)
{
    j2_msg tx[12];
    int got = 0, done = 0, rc;
    int64_t t0, deadline;
    if (n > 12)
        n = 12;
    b->st.exchanges++;
    /* drain: whatever is readable now answers an earlier exchange */
    for (int k = 0; k < 4; k++) {
        int q = 0;
        rc = b->read(b->rx, 2 * J2_MAX_READ, &q);
        if (rc != J2_NO_ERROR_KINOVA) {
            b->st.api_errors++;
            break;
        }
        b->st.late += q;
        if (q < 2 * J2_MAX_READ)
            break;
    }
    memcpy(tx, out, sizeof(j2_msg) * (size_t)n);   /* the vendor takes a non-const pointer */
    t0 = j2_now_us();
    rc = b->write(tx, n, &done);
    if (rc != J2_NO_ERROR_KINOVA) {
        b->st.api_errors++;
        memset(r, 0, sizeof *r);
        return J2_EIO;
    }
    if (done < n)
        b->st.short_writes++;
    if (j2_now_us() - t0 > b->timeout_us)
        b->st.slow++;
    deadline = t0 + b->timeout_us;
    j2_sleep_until_us(t0 + b->latency_us);
    for (;;) {
        int q = 0;
        rc = b->read(b->rx + got, 2 * J2_MAX_READ - got, &q);
        if (rc != J2_NO_ERROR_KINOVA) {
            b->st.api_errors++;
            memset(r, 0, sizeof *r);
            return J2_EIO;
        }
        if (q > 0)
            got += q;
        j2_sort_replies(b->rx, got, awaited, finger_awaited, ask_mask, r);
        if (complete(r, ask_mask) || got >= 2 * J2_MAX_READ || j2_now_us() >= deadline)
            break;
        {
            int64_t next = j2_now_us() + 100;
            j2_sleep_until_us(next < deadline ? next : deadline);
        }
    }
    b->st.missing += r->missing;
    b->st.duplicate += r->duplicate;
    b->st.unknown_addr += r->unknown_addr;
    b->st.invalid += r->invalid;
    b->st.other += r->other;
    b->st.error_reports += r->nerrors;
    return J2_OK;
}
