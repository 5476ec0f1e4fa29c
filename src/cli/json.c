/* A minimal streaming JSON writer for the command line's --json output.
 * SPDX-License-Identifier: MIT */
#include <math.h>

#include "cli.h"

static void sep(json_w *j, const char *key)
{
    if (j->need_comma[j->depth])
        fputc(',', j->f);
    j->need_comma[j->depth] = 1;
    if (j->depth > 0) {
        fputc('\n', j->f);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->f);
    }
    if (key)
        fprintf(j->f, "\"%s\": ", key);
}

void json_begin(json_w *j, FILE *f)
{
    j->f = f;
    j->depth = 0;
    for (int i = 0; i < 32; i++)
        j->need_comma[i] = 0;
}

static void open_(json_w *j, const char *key, char c)
{
    sep(j, key);
    fputc(c, j->f);
    if (j->depth < 31)
        j->depth++;
    j->need_comma[j->depth] = 0;
}

static void close_(json_w *j, char c)
{
    int had = j->need_comma[j->depth];
    if (j->depth > 0)
        j->depth--;
    if (had) {
        fputc('\n', j->f);
        for (int i = 0; i < j->depth; i++)
            fputs("  ", j->f);
    }
    fputc(c, j->f);
}

void json_obj(json_w *j, const char *key) { open_(j, key, '{'); }
void json_obj_end(json_w *j) { close_(j, '}'); }
void json_arr(json_w *j, const char *key) { open_(j, key, '['); }
void json_arr_end(json_w *j) { close_(j, ']'); }

void json_num(json_w *j, const char *key, double v, int decimals)
{
    sep(j, key);
    if (!isfinite(v))
        fputs("null", j->f);
    else
        fprintf(j->f, "%.*f", decimals, cli_nz(v, decimals));
}

double cli_nz(double v, int decimals)
{
    if (!(v <= 0.0))
        return v;
    char b[64];
    snprintf(b, sizeof b, "%.*f", decimals, v);
    for (const char *p = b; *p; p++)
        if (*p != '-' && *p != '0' && *p != '.')
            return v;
    return 0.0;
}

void json_int(json_w *j, const char *key, long v)
{
    sep(j, key);
    fprintf(j->f, "%ld", v);
}

void json_str(json_w *j, const char *key, const char *s)
{
    sep(j, key);
    fputc('"', j->f);
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(j->f, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(j->f, "\\u%04x", ch);
        else
            fputc(ch, j->f);
    }
    fputc('"', j->f);
}

void json_bool(json_w *j, const char *key, int v)
{
    sep(j, key);
    fputs(v ? "true" : "false", j->f);
}

void json_end(json_w *j) { fputc('\n', j->f); }
