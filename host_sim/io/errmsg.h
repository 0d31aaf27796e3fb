/* One-line error messages into a caller's buffer (host tools). */
#ifndef HOST_SIM_ERRMSG_H
#define HOST_SIM_ERRMSG_H

#include <stdarg.h>
#include <stddef.h>

/* printf into err[errlen] (truncating); nothing when err is NULL or
 * errlen is 0. */
void errmsg_set(char *err, size_t errlen, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* "PREFIX: MESSAGE" into err[errlen], MESSAGE being vprintf(fmt, ap) cut
 * at 511 characters; nothing when err is NULL or errlen is 0. The readers'
 * "FILE:LINE: ..." and "FILE: frame N: ..." messages. */
void errmsg_vprefix(char *err, size_t errlen, const char *prefix, const char *fmt, va_list ap);

#endif
