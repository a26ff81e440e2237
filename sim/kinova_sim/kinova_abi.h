/* kinova_abi: the vendor side of the Kinova RS-485 ABI, as the simulated arm
 * implements it (the vendor's Kinova.API.CommLayerUbuntu.h, in C). Written
 * independently of drivers/jaco2 on purpose: the simulator is the driver's
 * test oracle, so the two share no code and no constants.
 *
 * The C++ references (int &) of the vendor header are int * in the C ABI. */
#ifndef KSIM_ABI_H
#define KSIM_ABI_H

#include <stdint.h>

#define KSIM_NO_ERROR_KINOVA 1
#define KSIM_ERROR_NOT_INITIALIZED 1010
#define KSIM_ERROR_SENDPACKET_UNKNOWN 1014
#define KSIM_ERROR_NO_DEVICE_FOUND 1015
#define KSIM_ERROR_RS485_TIMEOUT 1020

#define KSIM_MSG_MAX_PER_PACKET 3   /* RS485 messages per USB packet */

typedef struct RS485_Message {
    short Command;
    unsigned char SourceAddress;
    unsigned char DestinationAddress;
    union {
        unsigned char DataByte[16];
        float DataFloat[4];
        unsigned int DataLong[4];
    } u;
} RS485_Message;
typedef char ksim_msg_is_20_bytes[(sizeof(RS485_Message) == 20) ? 1 : -1];
typedef char ksim_float_is_32[(sizeof(float) == 4 && sizeof(unsigned int) == 4) ? 1 : -1];

int InitCommunication(void);
int CloseCommunication(void);
int RS485_Activate(void);
int RS485_Read(RS485_Message *PackagesIn, int QuantityWanted, int *ReceivedQtyIn);
int RS485_Write(RS485_Message *PackagesOut, int QtyToSend, int *QtySent);

/* RS-485 command ids the firmware model knows */
#define KSIM_GET_ACTUALPOSITION 0x0001
#define KSIM_SEND_ACTUALPOSITION 0x0002
#define KSIM_POSITION_COMMAND 0x0010
#define KSIM_SEND_POSITION_CURRENT 0x0011
#define KSIM_SEND_ALL_VALUES_1 0x0015
#define KSIM_REPORT_ERROR 0x0030
#define KSIM_CLEAR_FAULT_FLAG 0x0033
#define KSIM_NACK 0x003E
#define KSIM_ACK 0x003F
#define KSIM_POSITION_AND_TORQUE 0x0200
#define KSIM_SWITCH_MODE_REQUEST 0x0203
#define KSIM_SWITCH_MODE_REPLY 0x0204
#define KSIM_TORQUE_SAFETY 0x0208
#define KSIM_TORQUE_FILTERS 0x0209
#define KSIM_TORQUE_LIMITS 0x0212
#define KSIM_TORQUE_FEEDFORWARD 0x0213
#define KSIM_TORQUE_PARAMS_1 0x0214
#define KSIM_TORQUE_PARAMS_2 0x0215
#define KSIM_PID_GAINS 0x0025

/* ---- the socket between the library and the arm process (SOCK_SEQPACKET) ---- */
#define KSIM_SOCKET_ENV "KINOVA_SIM_SOCKET"
#define KSIM_SOCKET_DEFAULT "/tmp/kinova_sim.sock"

enum ksim_pkt_type {
    KSIM_PKT_ACTIVATE = 1,  /* lib -> arm; answered by ACK */
    KSIM_PKT_WRITE = 2,     /* lib -> arm: n messages; answered by ACK (n accepted) */
    KSIM_PKT_ACK = 3,       /* arm -> lib */
    KSIM_PKT_REPLY = 4      /* arm -> lib: n messages, sent when they become readable */
};

typedef struct ksim_pkt {
    uint32_t type;
    uint32_t n;
    int64_t t_us;     /* WRITE: CLOCK_MONOTONIC us of the RS485_Write call (the latency counts from it) */
    RS485_Message m[KSIM_MSG_MAX_PER_PACKET];
} ksim_pkt;
#define KSIM_PKT_HEAD 16   /* bytes before m */

#endif
