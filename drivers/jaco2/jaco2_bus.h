/* jaco2_bus: the vendor library (Kinova.API.CommLayerUbuntu.so or the
 * simulated arm's libkinova_sim.so, same ABI) loaded with dlopen from an
 * explicit path, and one bus exchange: drain what is still pending (late
 * replies of an earlier exchange, counted), write, wait the bus latency,
 * read until every asked address answered or the reply timeout passed.
 *
 * The five vendor functions return J2_NO_ERROR_KINOVA (1) on success; the
 * C ABI of `int &` is `int *`. Nothing here allocates after j2_bus_open;
 * an exchange blocks only in the vendor calls and in clock_nanosleep up to
 * the reply timeout. */
#ifndef J2_BUS_H
#define J2_BUS_H

#include <stddef.h>
#include <stdint.h>
#include "jaco2_proto.h"

enum j2_status {
    J2_OK = 0,
    J2_EDLOPEN = -1,      /* the library could not be loaded */
    J2_EDLSYM = -2,       /* a vendor function is missing from it */
    J2_EINIT = -3,        /* InitCommunication / RS485_Activate failed */
    J2_EIO = -4,          /* RS485_Write / RS485_Read returned an error */
    J2_ENOREPLY = -5,     /* a joint did not answer an init step in J2_INIT_TRIES */
    J2_EREFUSED = -6,     /* a joint refused to switch to torque mode */
    J2_ESIGN = -7,        /* measured torque does not match +g(q) */
    J2_ESTOP = -8         /* interrupted by SIGINT/SIGTERM */
};
const char *j2_strerror(int status);

typedef int (*j2_fn_void)(void);
typedef int (*j2_fn_rw)(j2_msg *msgs, int qty, int *done);

typedef struct j2_bus_stats {
    int64_t exchanges;
    int64_t api_errors;        /* vendor calls that did not return 1 */
    int64_t short_writes;      /* RS485_Write sent fewer than asked */
    int64_t late;              /* replies drained before a write (an earlier exchange's) */
    int64_t missing;           /* asked addresses without their reply */
    int64_t duplicate, unknown_addr, invalid, other;
    int64_t error_reports;     /* 0x0030 received */
    int64_t slow;              /* exchanges whose write alone took longer than the reply timeout */
} j2_bus_stats;

typedef struct j2_bus {
    void *dl;
    j2_fn_void init, close, activate;
    j2_fn_rw read, write;
    int connected;
    int64_t latency_us, timeout_us;
    j2_bus_stats st;
    j2_msg rx[2 * J2_MAX_READ];
} j2_bus;

/* dlopen(path) and resolve InitCommunication, CloseCommunication,
 * RS485_Activate, RS485_Read, RS485_Write. J2_OK, or J2_EDLOPEN / J2_EDLSYM
 * with err naming the path, dlerror() and every missing function. */
int j2_bus_open(j2_bus *b, const char *path, int64_t latency_us, int64_t timeout_us,
                char *err, size_t errlen);
/* InitCommunication then RS485_Activate (joystick and USB API off until reboot). */
int j2_bus_connect(j2_bus *b, char *err, size_t errlen);
/* CloseCommunication (if connected) and dlclose. */
void j2_bus_close(j2_bus *b);

/* One exchange of n (<= 12) messages; see the top. The replies are sorted
 * into r (awaited codes and ask_mask as j2_sort_replies). J2_OK or J2_EIO. */
int j2_bus_exchange(j2_bus *b, const j2_msg *out, int n, unsigned awaited, unsigned finger_awaited,
                    unsigned ask_mask, j2_replies *r);

int64_t j2_now_us(void);
void j2_sleep_until_us(int64_t t_us);

#endif
