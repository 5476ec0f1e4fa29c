/* Number parsing shared by the library's text readers (internal).
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_CORE_PARSE_H
#define ZERMELO_CORE_PARSE_H

#include <stddef.h>

/* Length of the plain decimal number at the start of s:
 * [+-] digits [. digits] [(e|E) [+-] digits], with at least one digit
 * before or after the point; 0 if s does not start with one. Hexadecimal
 * ("0x19"), "inf", "nan" and strtod's other extensions are not decimals. */
size_t zm_decimal_length(const char *s);

/* The plain decimal number at the start of s (after leading blanks) as a
 * finite double: 0, *v set and *end after the number, or -1 (no decimal
 * there, or its magnitude overflows a double). */
int zm_parse_decimal(const char *s, double *v, const char **end);

/* The whole of s (leading blanks allowed, no other text) as a plain decimal:
 * 0 and *v set, or -1 (empty, not a decimal, trailing text, hexadecimal,
 * inf, nan, overflow). */
int zm_parse_finite(const char *s, double *v);

#endif
