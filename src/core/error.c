/* The library's single error path and warning list.
 * SPDX-License-Identifier: MIT */
#include "zermelo/error.h"

#include <gsl/gsl_errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

int zm_error_set(zm_error *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

int zm_error_prefix(zm_error *err, const char *fmt, ...)
{
    if (!err)
        return ZM_OK;
    char head[ZM_ERROR_MSG_LEN], old[ZM_ERROR_MSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(head, sizeof head, fmt, ap);
    va_end(ap);
    memcpy(old, err->msg, sizeof old);
    size_t n = strnlen(head, sizeof head - 1);
    size_t m = strnlen(old, sizeof old - 1);
    if (m > sizeof err->msg - 1 - n)
        m = sizeof err->msg - 1 - n;
    memcpy(err->msg, head, n);
    memcpy(err->msg + n, old, m);
    err->msg[n + m] = '\0';
    return err->code;
}

void zm_error_clear(zm_error *err)
{
    if (err) {
        err->code = ZM_OK;
        err->msg[0] = '\0';
    }
}

const char *zm_strerror(int code)
{
    switch (code) {
    case ZM_OK: return "success";
    case ZM_EINVAL: return "invalid argument";
    case ZM_ERANGE: return "value out of range";
    case ZM_EIO: return "input/output error";
    case ZM_EPARSE: return "parse error";
    case ZM_ENOMEM: return "out of memory";
    case ZM_ENOCONV: return "solver did not converge";
    case ZM_ENOTATTAINABLE: return "not attainable within the engine's limits";
    case ZM_EDAMAGED: return "the file is damaged: its reader crashed, hung or ran out of memory";
    default: return "unknown error";
    }
}

void zm_warn(zm_warnings *w, const char *fmt, ...)
{
    if (!w)
        return;
    char buf[ZM_WARNING_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    for (int i = 0; i < w->count; i++)
        if (strcmp(w->text[i], buf) == 0)
            return;
    if (w->count >= ZM_MAX_WARNINGS) {
        w->dropped++;
        return;
    }
    memcpy(w->text[w->count++], buf, sizeof buf);
}

void zm_warnings_clear(zm_warnings *w)
{
    if (w) {
        w->count = 0;
        w->dropped = 0;
    }
}

/* GSL's error handler is one global of the process: set once (the speed
 * solver calls zm_init from every thread of the route search, and an
 * unsynchronised store from many threads is a data race in C11 even when
 * every thread stores the same value). */
static pthread_once_t init_once = PTHREAD_ONCE_INIT;

static void init_gsl(void)
{
    gsl_set_error_handler_off();
}

void zm_init(void)
{
    pthread_once(&init_once, init_gsl);
}
