/* Linker script for the armctl embedded check on QEMU's mps2-an500 (ARM
 * MPS2 + AN500: Cortex-M7, double-precision FPU). Memory map from the AN500
 * application note as QEMU models it: ZBT SSRAM1 (4 MiB at 0) holds the
 * vector table and code, as flash would; ZBT SSRAM2/3 (4 MiB at 0x20000000)
 * holds data, bss and the stack. .data is stored after the code (LMA) and
 * copied to RAM by Reset_Handler, as on a board with real flash.
 *
 * The stack is a fixed 64 KiB block at the top of RAM (_stack_bottom ..
 * _estack), so the check program can paint it and measure each call's
 * high-water mark. There is no heap: nothing in the image calls malloc
 * (tests/embedded checks the call graph). */
ENTRY(Reset_Handler)

MEMORY
{
    SSRAM1 (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    SSRAM23 (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = 64K;

SECTIONS
{
    .text :
    {
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(8);
    } > SSRAM1

    /* unwind tables the C library's objects may carry; nothing uses them */
    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > SSRAM1

    .data : ALIGN(8)
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(8);
        _edata = .;
    } > SSRAM23 AT > SSRAM1
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(8)
    {
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(8);
        _ebss = .;
    } > SSRAM23

    .stack (NOLOAD) : ALIGN(8)
    {
        _stack_bottom = .;
        . = . + STACK_SIZE;
        _estack = .;
    } > SSRAM23

    /DISCARD/ : { *(.ARM.attributes.discard) }
}
