/* Status codes, error detail and warnings: the one error path of the library.
 * Every fallible function returns ZM_OK (0) or a negative ZM_E* code and, when
 * given a non-NULL zm_error, fills it with a message naming the cause.
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_ERROR_H
#define ZERMELO_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

enum {
    ZM_OK = 0,
    ZM_EINVAL = -1,        /* an argument is impossible (negative length, NaN, ...) */
    ZM_ERANGE = -2,        /* a value lies outside the range the method accepts */
    ZM_EIO = -3,           /* a file could not be opened, read or written */
    ZM_EPARSE = -4,        /* a file's syntax or a key is wrong */
    ZM_ENOMEM = -5,        /* allocation failed */
    ZM_ENOCONV = -6,       /* an iterative solver did not converge */
    ZM_ENOTATTAINABLE = -7, /* the engine cannot reach the requested point */
    ZM_EDAMAGED = -8        /* a file is damaged: its reader crashed, hung or ran out of memory */
};

#define ZM_ERROR_MSG_LEN 512

/* Detail of the last failure: the code and a human-readable message
 * ("ships/b.ship:14: key 'draught_aft_m' must be positive, got -3"). */
typedef struct zm_error {
    int code;
    char msg[ZM_ERROR_MSG_LEN];
} zm_error;

/* Records code and a printf-style message in err (which may be NULL) and
 * returns code, so that callers write `return zm_error_set(err, ZM_EINVAL, ...)`.
 * This is the single place errors are raised: break here to catch them all. */
int zm_error_set(zm_error *err, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Prefixes an existing message with context ("ships/b.ship: " + msg). */
int zm_error_prefix(zm_error *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Clears err (code ZM_OK, empty message). err may be NULL. */
void zm_error_clear(zm_error *err);

/* Static text of a status code ("invalid argument", ...). Never NULL. */
const char *zm_strerror(int code);

/* Warnings: extrapolation beyond a method's range and similar conditions
 * that do not stop the computation. Duplicates are stored once; past
 * ZM_MAX_WARNINGS further warnings are counted in `dropped`. */
#define ZM_MAX_WARNINGS 16
#define ZM_WARNING_LEN 200
typedef struct zm_warnings {
    int count;
    int dropped;
    char text[ZM_MAX_WARNINGS][ZM_WARNING_LEN];
} zm_warnings;

/* Adds a warning to w (which may be NULL: then nothing happens). */
void zm_warn(zm_warnings *w, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void zm_warnings_clear(zm_warnings *w);

/* Turns off GSL's aborting error handler, once per process (pthread_once:
 * safe to call from any number of threads). Library entry points that call
 * GSL invoke it; applications may call it once at start-up. */
void zm_init(void);

#ifdef __cplusplus
}
#endif
#endif
