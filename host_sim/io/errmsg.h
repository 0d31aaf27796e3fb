/* One-line error messages into a caller's buffer (host tools). */
#ifndef HOST_SIM_ERRMSG_H
#define HOST_SIM_ERRMSG_H

#include <stddef.h>

/* printf into err[errlen] (truncating); nothing when err is NULL or
 * errlen is 0. */
void errmsg_set(char *err, size_t errlen, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif
