/* Number parsing shared by the library's text readers.
 * SPDX-License-Identifier: MIT */
#include "parse.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

static int digit(char c)
{
    return c >= '0' && c <= '9';
}

size_t zm_decimal_length(const char *s)
{
    size_t k = 0, mant = 0;
    if (s[k] == '+' || s[k] == '-')
        k++;
    while (digit(s[k]))
        k++, mant++;
    if (s[k] == '.') {
        k++;
        while (digit(s[k]))
            k++, mant++;
    }
    if (mant == 0)
        return 0;
    if (s[k] == 'e' || s[k] == 'E') {
        size_t x = k + 1;
        if (s[x] == '+' || s[x] == '-')
            x++;
        if (digit(s[x])) {
            while (digit(s[x]))
                x++;
            k = x;
        }
    }
    return k;
}

int zm_parse_decimal(const char *s, double *v, const char **end)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t len = zm_decimal_length(s);
    if (len == 0)
        return -1;
    char *e;
    errno = 0;
    double x = strtod(s, &e);
    /* strtod reads the same decimal (it is a subset of its syntax); an
     * overflow gives HUGE_VAL, an underflow a tiny or zero value (kept) */
    if (e != s + len || !isfinite(x))
        return -1;
    *v = x;
    if (end)
        *end = e;
    return 0;
}

int zm_parse_finite(const char *s, double *v)
{
    const char *end;
    double x;
    if (zm_parse_decimal(s, &x, &end) != 0 || *end != '\0')
        return -1;
    *v = x;
    return 0;
}
