/* Start-up code for the QEMU MPS2 boards (AN386: Cortex-M4F, AN385: Cortex-M3) that the
 * test suite runs the generated C on. The vector table holds the initial stack pointer and
 * the reset handler; the reset handler enables the FPU (where there is one) through CPACR
 * before any floating-point instruction, zeroes .bss, opens newlib's semihosting streams
 * (rdimon) and exits through semihosting with main's return value. */
#include <stdint.h>
#include <stdlib.h>

extern int main(void);
extern void initialise_monitor_handles(void);
extern uint32_t __bss_start__, __bss_end__, __stack_top__;

void Reset_Handler(void);
void Fault_Handler(void);
void _init(void);
void _fini(void);

void Fault_Handler(void) {
    /* A fault ends the run with a distinctive exit code instead of hanging QEMU. */
    exit(99);
}

__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top__,
    Reset_Handler,
    Fault_Handler, /* NMI */
    Fault_Handler, /* HardFault */
    Fault_Handler, /* MemManage */
    Fault_Handler, /* BusFault */
    Fault_Handler, /* UsageFault */
    0, 0, 0, 0,
    Fault_Handler, /* SVCall */
    Fault_Handler, /* DebugMonitor */
    0,
    Fault_Handler, /* PendSV */
    Fault_Handler, /* SysTick */
};

void Reset_Handler(void) {
    uint32_t *p;
#if defined(__ARM_FP)
    /* CPACR (0xE000ED88): full access to CP10 and CP11, the FPU. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    for (p = &__bss_start__; p < &__bss_end__; ++p) {
        *p = 0;
    }
    initialise_monitor_handles();
    exit(main());
}

/* newlib's exit runs __libc_fini_array, which calls these; there are no constructors. */
void _init(void) {}
void _fini(void) {}
