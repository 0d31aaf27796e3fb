/*
 * ARM semihosting for the emulated target (qemu -semihosting-config
 * enable=on,target=native). bkpt 0xAB with r0 = operation, r1 = argument.
 */
#ifndef HAL_QEMU_SEMIHOST_H
#define HAL_QEMU_SEMIHOST_H

#define SH_SYS_WRITEC 0x03
#define SH_SYS_WRITE0 0x04
#define SH_SYS_OPEN 0x01
#define SH_SYS_WRITE 0x05
#define SH_SYS_EXIT 0x18
#define SH_ADP_STOPPED_APPLICATION_EXIT 0x20026 /* qemu exits 0 */
#define SH_ADP_STOPPED_RUNTIME_ERROR 0x20023    /* qemu exits 1 */

/* SYS_WRITEC / SYS_WRITE0 go to the debug console: qemu 7.2 writes it to
 * its own stderr (unless -semihosting-config ...,chardev=ID). */
void sh_writec(char c);
void sh_write0(const char *s); /* NUL-terminated string */
/* Host standard output: SYS_WRITE on the handle of SYS_OPEN(":tt", "w")
 * (qemu maps ":tt" opened for writing to its stdout), opened on first use;
 * falls back to sh_write0 when the open fails. */
void sh_write_stdout(const char *s, unsigned len);
void sh_exit_success(void) __attribute__((noreturn));
void sh_exit_failure(void) __attribute__((noreturn));
/* Helpers built on sh_write0: decimal (no printf). */
void sh_put_u64(unsigned long long v);

#endif
