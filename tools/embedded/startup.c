/* Start-up and semihosting for the armctl embedded check on a Cortex-M7
 * (QEMU's mps2-an500; linker script mps2_an500.ld).
 *
 * Just what a bare-metal C99 program needs and nothing of newlib's crt0:
 * the ARMv7-M vector table, a reset handler that enables the FPU (CP10/CP11
 * in CPACR, before the first floating-point instruction: main's), copies
 * .data and zeroes .bss, then calls main; a fault handler that reports the
 * faulting PC and CFSR and stops (core/'s asserts are __builtin_trap() in
 * this build, tools/embedded/include/assert.h: a failed assert is a UDF
 * instruction, a UsageFault escalated to HardFault, and lands here); and
 * the three ARM semihosting calls the check uses (SYS_WRITE0, SYS_GET_CMDLINE,
 * SYS_EXIT_EXTENDED), trapped with BKPT 0xAB and served by QEMU
 * (-semihosting-config enable=on). Output goes through semihosting only:
 * no UART driver, no newlib stdio. */
#include <stdint.h>

#include "emb.h"

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];
int main(void);

void Reset_Handler(void);
void Fault_Handler(void);
void emb_fault_report(const uint32_t *frame, uint32_t exc_return);

typedef void (*emb_vector)(void);

/* Initial stack pointer, then 15 exception vectors (reset, NMI, HardFault,
 * MemManage, BusFault, UsageFault, 4 reserved, SVC, DebugMon, reserved,
 * PendSV, SysTick). No interrupt is enabled, so no IRQ vectors follow. */
struct emb_vectors {
    void *sp;
    emb_vector handler[15];
};

__attribute__((section(".vectors"), used)) static const struct emb_vectors emb_vector_table = {
    _estack,
    {Reset_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, 0,
     0, 0, 0, Fault_Handler, Fault_Handler, 0, Fault_Handler, Fault_Handler}};

#define EMB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define EMB_CFSR (*(volatile uint32_t *)0xE000ED28u)
#define EMB_HFSR (*(volatile uint32_t *)0xE000ED2Cu)

void Reset_Handler(void)
{
    EMB_CPACR |= 0xFu << 20; /* CP10, CP11: full access */
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (uint32_t *s = _sidata, *d = _sdata; d < _edata;)
        *d++ = *s++;
    for (uint32_t *d = _sbss; d < _ebss;)
        *d++ = 0;
    emb_exit(main());
}

/* Finds the exception frame (MSP or PSP, from EXC_RETURN bit 2) and passes
 * it on: naked, so no prologue moves the stack first. */
__attribute__((naked)) void Fault_Handler(void)
{
    __asm__ volatile("tst lr, #4\n\t"
                     "ite eq\n\t"
                     "mrseq r0, msp\n\t"
                     "mrsne r0, psp\n\t"
                     "mov r1, lr\n\t"
                     "b emb_fault_report\n\t");
}

/* frame: r0 r1 r2 r3 r12 lr pc xpsr as the core stacked them. */
void emb_fault_report(const uint32_t *frame, uint32_t exc_return)
{
    char line[80] = "TRAP pc=";
    char *p = line + 8;
    p = emb_hex32(p, frame[6]);
    *p++ = ' ';
    for (const char *s = "cfsr="; *s;)
        *p++ = *s++;
    p = emb_hex32(p, EMB_CFSR);
    *p++ = ' ';
    for (const char *s = "hfsr="; *s;)
        *p++ = *s++;
    p = emb_hex32(p, EMB_HFSR);
    *p++ = '\n';
    *p = '\0';
    (void)exc_return;
    emb_write(line);
    emb_exit(3);
}

char *emb_hex32(char *p, uint32_t v)
{
    static const char digits[] = "0123456789abcdef";
    for (int sh = 28; sh >= 0; sh -= 4)
        *p++ = digits[(v >> sh) & 0xFu];
    return p;
}

/* One semihosting call: r0 = operation, r1 = parameter block; returns r0. */
static uint32_t emb_semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void emb_write(const char *s)
{
    emb_semihost(0x04u, s); /* SYS_WRITE0 */
}

int emb_cmdline(char *buf, int len)
{
    struct {
        char *buf;
        int len;
    } block = {buf, len};
    if (emb_semihost(0x15u, &block) != 0) /* SYS_GET_CMDLINE */
        return -1;
    return block.len;
}

void emb_exit(int code)
{
    /* SYS_EXIT_EXTENDED: reason ADP_Stopped_ApplicationExit, subcode = exit code */
    const uint32_t block[2] = {0x20026u, (uint32_t)code};
    emb_semihost(0x20u, block);
    for (;;)
        __asm__ volatile("wfi");
}
