/* ISO 8601 UTC times: UTC seconds since 1970-01-01 inside the library,
 * "2023-07-20T10:00:00Z" in files and on the command line. Parsing names
 * the text and what is wrong with it.
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ISOTIME_H
#define ZERMELO_ISOTIME_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Parses "YYYY-MM-DD[(T| )hh[:mm[:ss[.fff]]]][Z|z|+hh[:mm]|-hh[:mm]]" (also
 * "2026-01-14T06Z" and "2026-01-14 06:00"; no zone means UTC) into UTC
 * seconds since 1970-01-01. Returns 0, or -1 with a message naming the text
 * and what is wrong in why (may be NULL). */
int zm_iso_time_parse(const char *text, double *t_s, char *why, size_t why_len);

/* Writes t_s rounded to the second as "2023-07-20T10:00:00Z" (buf of at
 * least 21 bytes); "invalid" for a non-finite time or a year outside
 * 0000-9999. */
void zm_iso_time_format(double t_s, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
