/* Bare-metal start for the Arm MPS2 AN386 board (Cortex-M4F), as
 * qemu-system-arm models it: the vector table, and a reset handler that
 * turns the FPU on (CPACR: CP10 and CP11, full access), copies .data,
 * clears .bss and runs main. stdio and the exit code go to the host through
 * semihosting (newlib's rdimon), so that .ci/cross reads the self-test's
 * counts and status as on the Linux targets. A fault exits with 99. */
#include <stdint.h>
#include <stdlib.h>

extern uint32_t _estack, _sidata, _sdata, _edata, _sbss, _ebss;
extern void initialise_monitor_handles(void);
int main(void);
void reset_handler(void);
void fault_handler(void);

/* The initial stack pointer, then reset, NMI, hard fault, memory
 * management, bus and usage faults: addresses, as the core reads them. */
__attribute__((section(".vectors"), used)) static const uintptr_t vectors[7] = {
    (uintptr_t)&_estack,      (uintptr_t)reset_handler, (uintptr_t)fault_handler, (uintptr_t)fault_handler,
    (uintptr_t)fault_handler, (uintptr_t)fault_handler, (uintptr_t)fault_handler,
};

void fault_handler(void)
{
    exit(99);
}

void reset_handler(void)
{
    volatile uint32_t *const cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm volatile("dsb\n\tisb");
    for (uint32_t *s = &_sidata, *d = &_sdata; d < &_edata;) {
        *d++ = *s++;
    }
    for (uint32_t *d = &_sbss; d < &_ebss;) {
        *d++ = 0;
    }
    initialise_monitor_handles();
    exit(main());
}
