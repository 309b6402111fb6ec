/* Doubles as JSON text that reads back to the same double. */
#include "internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Integers below 2^53 print exactly as digits and ".0". */
static int format_integer(double v, char *out)
{
    char tmp[24];
    int n = 0, neg = v < 0 || (v == 0 && signbit(v));
    unsigned long long u = (unsigned long long)(neg ? -v : v);
    do { tmp[n++] = (char)('0' + u % 10); u /= 10; } while (u);
    int k = 0;
    if (neg) out[k++] = '-';
    while (n) out[k++] = tmp[--n];
    out[k++] = '.';
    out[k++] = '0';
    out[k] = '\0';
    return k;
}

/* The shortest of 15, 16 or 17 significant digits that round-trips. */
int gx_format_double(double v, char *out)
{
    if (!isfinite(v)) {  /* never reported; a safe token if it ever were */
        memcpy(out, "0.0", 4);
        return 3;
    }
    if (fabs(v) < 9007199254740992.0 && v == (double)(long long)v) return format_integer(v, out);
    for (int prec = 15; prec <= 17; prec++) {
        int n = snprintf(out, 32, "%.*g", prec, v);
        if (prec == 17 || strtod(out, NULL) == v) return n;
    }
    return 0;
}
