/* SI <-> Q conversions; see fxconv.h. */
#include "fxconv.h"

#include <math.h>

int32_t fxc_from(double v, int frac, uint32_t *sat)
{
    double s = ldexp(v, frac);
    if (!(s < 2147483647.0)) { /* also catches NaN */
        if (s != s) {
            s = 0;
        } else {
            s = 2147483647.0;
        }
        (*sat)++;
    } else if (s < -2147483648.0) {
        s = -2147483648.0;
        (*sat)++;
    }
    return (int32_t)llround(s);
}

double fxc_to(int32_t v, int frac) { return ldexp((double)v, -frac); }
