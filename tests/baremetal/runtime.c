/* Minimal bare-metal runtime for the firmware-core link check (preset baremetal-check).
 * Cortex-M7 with FPv5-D16. Provides the reset handler, .data/.bss set-up and the few
 * syscalls newlib may reference for non-heap functions. It deliberately provides NO
 * _sbrk: newlib's malloc (and so operator new) needs it, so any heap use anywhere in the
 * firmware core is an "undefined reference to `_sbrk'" link error. */
#include <stdint.h>

extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_top;
extern void __libc_init_array(void);
extern int main(void);

void _init(void) {}
void _fini(void) {}

void Reset_Handler(void) {
  uint32_t* src = &__data_load;
  for (uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
  /* enable the FPU: CPACR CP10/CP11 full access */
  *(volatile uint32_t*)0xE000ED88u |= (0xFu << 20);
  __asm volatile("dsb\n isb");
  __libc_init_array();
  (void)main();
  for (;;) {
  }
}

static void default_handler(void) {
  for (;;) {
  }
}

__attribute__((section(".isr_vector"), used)) const void* const vector_table[16] = {
    &__stack_top, (const void*)Reset_Handler, (const void*)default_handler, (const void*)default_handler,
    (const void*)default_handler, (const void*)default_handler, (const void*)default_handler, 0, 0, 0, 0,
    (const void*)default_handler, (const void*)default_handler, 0, (const void*)default_handler,
    (const void*)default_handler};

/* Syscalls without a heap. */
void _exit(int status) {
  (void)status;
  for (;;) {
  }
}
int _kill(int pid, int sig) {
  (void)pid;
  (void)sig;
  return -1;
}
int _getpid(void) { return 1; }
