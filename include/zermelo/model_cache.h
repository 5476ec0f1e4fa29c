/* The response models of a set of engine settings read from the file
 * store (zermelo/response_cache.h) or built and saved there: the key and
 * the image of zermelo/response.h, the bytes of zermelo/response_cache.h.
 * The leg evaluator gets its models through a zm_model_cache
 * (zm_leg_config.models).
 * Layer: routing
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_MODEL_CACHE_H
#define ZERMELO_MODEL_CACHE_H

#include <stddef.h>

#include "zermelo/error.h"
#include "zermelo/response.h"
#include "zermelo/response_cache.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The cache file of these models in directory dir, into path[cap]. */
int zm_response_cache_path(const char *dir, const zm_ship *ship, int condition,
                           const zm_engine_setting *settings, int n, char *path, size_t cap,
                           zm_error *err);

/* Saves models[0..n-1], built for ship, condition and settings[0..n-1] by
 * one zm_response_build_set (ZM_EINVAL, naming path, if a model was built
 * for something else or they do not share a wave table), to path
 * atomically. ZM_EIO naming path and the reason when it cannot be
 * written; nothing is left behind then. */
int zm_response_cache_save(const char *path, const zm_ship *ship, int condition,
                           const zm_engine_setting *settings, int n, zm_response *const *models,
                           zm_error *err);

/* Reads the models of ship, condition and settings[0..n-1] from path into
 * out[0..n-1] (destroy each with zm_response_destroy; they refer to ship,
 * which must outlive them). ZM_RESPONSE_CACHE_ABSENT (positive) when there
 * is no such file; ZM_EPARSE with a message naming path and the fault when
 * the file is not a cache file (bad magic), of another format version,
 * written for other models (wrong key), truncated or longer than declared,
 * or fails its checksum; ZM_EIO when it cannot be read; ZM_ENOMEM. On any
 * outcome but ZM_OK out[] is NULL. */
int zm_response_cache_load(const char *path, const zm_ship *ship, int condition,
                           const zm_engine_setting *settings, int n, zm_response **out,
                           zm_error *err);

/* Where a set of models came from (zm_response_build_set_cached). */
typedef struct zm_response_cache_info {
    int nmodels;
    int from_cache;                  /* 1: read from path */
    int saved;                       /* 1: built and saved to path */
    int pruned;                      /* older cache files removed after the save */
    double wall_s;                   /* time to read, or to build and save */
    char path[1024];                 /* the cache file; "" without a cache directory */
    char note[2 * ZM_ERROR_MSG_LEN]; /* why a file was not used or could not be saved
                                    (naming it and the fault), "" otherwise */
} zm_response_cache_info;

/* zm_response_build_set through the cache in directory dir (NULL or "":
 * no cache, a plain build): the set is read from its file when that is
 * valid; otherwise built and saved (replacing a stale or corrupt file), and
 * the directory pruned to ZM_RESPONSE_CACHE_MAX_BYTES. A
 * cache that fails (a corrupt file, a directory that cannot be written) is
 * never an error: info->note says what happened, and the models are built.
 * info may be NULL. Errors are those of zm_response_build_set. */
int zm_response_build_set_cached(const zm_ship *ship, int condition,
                                 const zm_engine_setting *settings, int n, const char *dir,
                                 zm_response **out, zm_response_cache_info *info, zm_error *err);

/* The models of a voyage's evaluators through one cache directory, and
 * what the sets asked of it did: the leg evaluator's source of models
 * (zm_leg_config.models). Not for several threads at once. */
typedef struct zm_model_cache {
    char dir[1024];              /* "" : no cache, every set built */
    zm_response_cache_info last; /* the last set's */
    int sets, from_cache;        /* sets asked for, of them read back */
    char notes[1024];            /* the cache's trouble over all sets, "" if none */
} zm_model_cache;

/* Empty, with cache directory dir (NULL or "": none; ZM_EINVAL when the
 * name does not fit). */
int zm_model_cache_init(zm_model_cache *c, const char *dir, zm_error *err);

/* zm_response_build_set_cached in c's directory, counted in c. */
int zm_model_cache_build_set(zm_model_cache *c, const zm_ship *ship, int condition,
                             const zm_engine_setting *settings, int n, zm_response **out,
                             zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
