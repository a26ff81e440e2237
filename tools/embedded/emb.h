/* The embedded check's platform layer (startup.c): semihosted output, the
 * command line and exit, on the Cortex-M7 target only. */
#ifndef ARMCTL_EMB_H
#define ARMCTL_EMB_H

#include <stdint.h>

/* Write a NUL-terminated string to the host's stdout (SYS_WRITE0). */
void emb_write(const char *s);
/* Copy the semihosting command line into buf (len bytes); its length, or -1. */
int emb_cmdline(char *buf, int len);
/* Stop the program; QEMU exits (its status is not relied on: the output ends with a sentinel). */
void emb_exit(int code) __attribute__((noreturn));
/* Eight lower-case hex digits of v at p; returns the end. */
char *emb_hex32(char *p, uint32_t v);

#endif
