/* The response models of a set of settings through the file cache: the
 * key and image of src/physics/response_io.c kept by the byte store of
 * src/formats/response_cache.c; a set read back when its file is valid,
 * else built (zm_response_build_set) and saved. Contracts in
 * include/zermelo/model_cache.h.
 * SPDX-License-Identifier: MIT */
#include "zermelo/model_cache.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int zm_response_cache_path(const char *dir, const zm_ship *ship, int condition,
                           const zm_engine_setting *settings, int n, char *path, size_t cap,
                           zm_error *err)
{
    char key[ZM_RESPONSE_CACHE_KEY_LEN];
    int rc = zm_response_cache_key(ship, condition, settings, n, key, err);
    return rc ? rc : zm_response_file_path(dir, key, path, cap, err);
}

int zm_response_cache_save(const char *path, const zm_ship *ship, int condition,
                           const zm_engine_setting *settings, int n, zm_response *const *models,
                           zm_error *err)
{
    unsigned char *image;
    size_t len;
    int rc = zm_response_encode(ship, condition, settings, n, models, path, &image, &len, err);
    if (rc)
        return rc;
    rc = zm_response_file_write(path, image, len, err);
    free(image);
    return rc;
}

int zm_response_cache_load(const char *path, const zm_ship *ship, int condition,
                           const zm_engine_setting *settings, int n, zm_response **out,
                           zm_error *err)
{
    for (int k = 0; settings && k < n && k < 64; k++)
        out[k] = NULL;
    unsigned char *image;
    size_t len;
    int rc = zm_response_file_read(path, &image, &len, err);
    if (rc)
        return rc;
    rc = zm_response_decode(image, len, path, ship, condition, settings, n, out, err);
    free(image);
    return rc;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int zm_response_build_set_cached(const zm_ship *ship, int condition,
                                 const zm_engine_setting *settings, int n, const char *dir,
                                 zm_response **out, zm_response_cache_info *info, zm_error *err)
{
    zm_response_cache_info dummy;
    if (!info)
        info = &dummy;
    memset(info, 0, sizeof *info);
    info->nmodels = n;
    double t0 = now_s();
    zm_error why_load = {0}, why_save = {0};
    int rc;
    if (dir && dir[0]) {
        rc = zm_response_cache_path(dir, ship, condition, settings, n, info->path,
                                    sizeof info->path, &why_load);
        if (rc == ZM_OK)
            rc = zm_response_cache_load(info->path, ship, condition, settings, n, out, &why_load);
        if (rc == ZM_OK) {
            info->from_cache = 1;
            zm_response_file_touch(info->path); /* used now: the last to be pruned */
            info->wall_s = now_s() - t0;
            zm_error_clear(err);
            return ZM_OK;
        }
        if (rc > 0) /* absent: the usual first run */
            why_load.msg[0] = '\0';
    }
    rc = zm_response_build_set(ship, condition, settings, n, out, err);
    if (rc)
        return rc;
    if (info->path[0] &&
        zm_response_cache_save(info->path, ship, condition, settings, n, out, &why_save) == ZM_OK) {
        info->saved = 1;
        info->pruned = zm_response_file_prune(dir, info->path, ZM_RESPONSE_CACHE_MAX_BYTES);
    }
    if (why_load.msg[0] || why_save.msg[0])
        snprintf(info->note, sizeof info->note, "%.480s%s%s%.480s", why_load.msg,
                 why_load.msg[0] ? "; not used, rebuilt" : "",
                 why_save.msg[0] ? (why_load.msg[0] ? "; not saved: " : "not saved: ") : "",
                 why_save.msg);
    info->wall_s = now_s() - t0;
    return ZM_OK;
}

int zm_model_cache_init(zm_model_cache *c, const char *dir, zm_error *err)
{
    memset(c, 0, sizeof *c);
    if (!dir)
        return ZM_OK;
    int w = snprintf(c->dir, sizeof c->dir, "%s", dir);
    if (w < 0 || (size_t)w >= sizeof c->dir) {
        c->dir[0] = '\0';
        return zm_error_set(err, ZM_EINVAL, "response-model cache: directory name too long: %s",
                            dir);
    }
    return ZM_OK;
}

int zm_model_cache_build_set(zm_model_cache *c, const zm_ship *ship, int condition,
                             const zm_engine_setting *settings, int n, zm_response **out,
                             zm_error *err)
{
    int rc = zm_response_build_set_cached(ship, condition, settings, n, c->dir, out, &c->last, err);
    c->sets++;
    c->from_cache += c->last.from_cache;
    if (c->last.note[0]) {
        size_t k = strlen(c->notes);
        snprintf(c->notes + k, sizeof c->notes - k, "%s%.400s", k ? "; " : "", c->last.note);
    }
    return rc;
}
