/* Semihosting calls; see semihost.h. */
#include "semihost.h"

static int sh_call(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void sh_writec(char c) { (void)sh_call(SH_SYS_WRITEC, &c); }

void sh_write0(const char *s) { (void)sh_call(SH_SYS_WRITE0, s); }

static int tt_out = -2; /* -2 not opened yet, -1 open failed */

void sh_write_stdout(const char *s, unsigned len)
{
    if (tt_out == -2) {
        static const char tt[] = ":tt";
        const unsigned open_args[3] = {(unsigned)(unsigned long)tt, 4u /* "w" */, 3u};
        tt_out = sh_call(SH_SYS_OPEN, open_args);
        if (tt_out < 0) {
            tt_out = -1;
        }
    }
    if (tt_out >= 0) {
        const unsigned wr_args[3] = {(unsigned)tt_out, (unsigned)(unsigned long)s, len};
        (void)sh_call(SH_SYS_WRITE, wr_args);
    } else {
        sh_write0(s);
    }
}

/* AArch32 SYS_EXIT: r1 holds the reason code itself, not a pointer. */
void sh_exit_success(void)
{
    for (;;) {
        (void)sh_call(SH_SYS_EXIT, (const void *)SH_ADP_STOPPED_APPLICATION_EXIT);
    }
}

void sh_exit_failure(void)
{
    for (;;) {
        (void)sh_call(SH_SYS_EXIT, (const void *)SH_ADP_STOPPED_RUNTIME_ERROR);
    }
}

void sh_put_u64(unsigned long long v)
{
    char b[24];
    int i = 23;
    b[i] = '\0';
    do {
        b[--i] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v != 0);
    sh_write0(&b[i]);
}
