/* Fast response model of the speed core for the router: per ship, loading
 * condition and engine setting, tables in the shape variables only, scaled
 * exactly by the physics (wave loads with Hs^2, wind loads with the square
 * of the relative wind speed), solved for speed by a few Newton steps.
 * Its error against zm_speed_solve is measured in tests/test_response.c.
 * Layer: physics
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_RESPONSE_H
#define ZERMELO_RESPONSE_H

#include <stddef.h>
#include <stdint.h>

#include "zermelo/engine.h"
#include "zermelo/error.h"
#include "zermelo/seastate.h"
#include "zermelo/ship.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct zm_response zm_response;

typedef enum zm_response_status {
    ZM_RESPONSE_OK = 0,
    ZM_RESPONSE_ENGINE_LIMIT, /* an engine limit binds (limit says which) */
    ZM_RESPONSE_OUTSIDE       /* outside the tables (very slow ship, period beyond the table,
                                 drift beyond the lateral table): use zm_speed_solve */
} zm_response_status;

/* Why a point is outside the tables (bits of zm_response_point.outside). */
enum {
    ZM_OUTSIDE_PERIOD = 1,       /* T1 beyond the table (1-30 s) with waves present */
    ZM_OUTSIDE_SPEED = 2,        /* speed beyond 0.25-1.12 x the calm speed */
    ZM_OUTSIDE_LATERAL = 4,      /* drift or rudder beyond the lateral table */
    ZM_OUTSIDE_LIMIT_ONSET = 8,  /* an engine limit sets in within the interpolation cell */
    ZM_OUTSIDE_NOCONV = 16,      /* the surge balance did not settle on the tables */
    ZM_OUTSIDE_SLOW = 32         /* the balance lies below the table: under 0.25 x calm speed */
};

typedef struct zm_response_point {
    zm_response_status status;
    int outside;                 /* ZM_OUTSIDE_* bits when status is ZM_RESPONSE_OUTSIDE */
    zm_engine_limit limit;
    double stw_mps, sog_mps, cog_rad, heading_rad;
    double drift_rad, rudder_rad;
    double prop_rev_s, power_w, fuel_kg_s;
} zm_response_point;

/* Builds the model for one condition and engine setting (ZM_MODE_SPEED is
 * not supported: ZM_EINVAL). Takes about a second; the ship must outlive
 * the model. */
int zm_response_build(const zm_ship *ship, int condition, const zm_engine_setting *setting,
                      zm_response **out, zm_error *err);
void zm_response_destroy(zm_response *m);

/* Models of one condition at n settings (1-64) into out[0..n-1], sharing
 * one wave table (per Hs^2 over T1, heading and speed, most of a build's
 * work, and the same for every setting) over all their speed ranges, at no
 * coarser a speed step than a model of its own; the T1 rows and then the
 * settings' other tables are built in parallel. The same answers as
 * zm_response_build to within the interpolation in speed (tested). On an
 * error every model is freed and out[] is NULL. Destroy each model with
 * zm_response_destroy (the table goes with the last). */
int zm_response_build_set(const zm_ship *ship, int condition, const zm_engine_setting *settings,
                          int n, zm_response **out, zm_error *err);

/* Attainable speed and engine state at true heading heading_rad in sea
 * (not validated here: the caller checks sea states once with
 * zm_sea_state_check). Never fails; out->status says whether the point lies
 * within the tables. Thread-safe (reads the model only). */
void zm_response_eval(const zm_response *m, const zm_sea_state *sea, double heading_rad,
                      zm_response_point *out);

/* Same, for a wanted course over ground: the heading is found by secant
 * iteration on the crab angle (current and leeway) until the course over
 * ground is within 1e-6 rad of track_rad, or the last secant step is under
 * 2e-3 rad and taken on the line through the last two solves (the answer
 * interpolated there, within about 2e-6 rad of the track); 1e-4 rad where
 * the speed's own tolerance makes the course jitter by more. A course that
 * does not settle (the heading's solutions jump, or no heading makes good
 * the track) is ZM_RESPONSE_OUTSIDE with ZM_OUTSIDE_NOCONV. */
void zm_response_eval_track(const zm_response *m, const zm_sea_state *sea, double track_rad,
                            zm_response_point *out);

/* The same from a settled answer nearby (hint: the previous piece of a
 * leg, ZM_RESPONSE_OK or ZM_RESPONSE_ENGINE_LIMIT; anything else, or NULL,
 * is ignored): the search starts at hint's crab angle, speed and drift
 * instead of estimating them. The answer meets the same tolerances; it
 * differs from the cold start's within them (about 1e-6 rad, 1e-4 m/s). */
void zm_response_eval_track_from(const zm_response *m, const zm_sea_state *sea, double track_rad,
                                 const zm_response_point *hint, zm_response_point *out);

/* Calm-water speed of the model's setting [m/s]. */
double zm_response_calm_speed(const zm_response *m);

/* ---- The response models as bytes (their file cache: response_cache.h) --
 * A set of models (zm_response_build_set, or n = 1 of zm_response_build) is
 * saved to one file and read back for the same ship, condition and settings
 * instead of being rebuilt (a file read of about 15 MB for five settings
 * instead of seconds of building). A set, not a model per file: the models
 * of a set share a wave table over all their speeds, so a model's tables
 * depend on its companions, and a set read back is bit for bit the set
 * zm_response_build_set would build (a route does not depend on the state
 * of the cache).
 *
 * Key: a hash (FNV-1a 64) of the key material, which the file also stores
 * whole and which is compared byte for byte on loading (no hash collision
 * can pass): the format version ZM_RESPONSE_CACHE_VERSION; a hash of the
 * physics sources and build flags (ZM_PHYSICS_HASH, from the Makefile:
 * src/core, src/physics and include/zermelo, the compiler and its flags);
 * sizeof(struct zm_response), sizeof(zm_ship), pointer size, byte order and
 * double format; the table sizes and ranges (src/physics/response_tables.h);
 * the condition index; each setting's mode, value and overload flag; and
 * every byte of the zm_ship, except what is not physics (its name, type,
 * file path, the conditions' names) and the addresses of its tables, whose
 * contents (rows, columns, values) are added instead. Padding bytes count as
 * they are: a ship from zm_ship_load is calloc'ed; garbage there can only
 * make keys differ (a rebuild), never match.
 *
 * File <dir>/response-<16 hex digits of the key>.zmr, in the machine's byte
 * order: 32 bytes of header (magic "ZMRESP\r\n", u32 version, u32 number
 * of models, u64 key length, u64 payload length), the key material, the
 * payload (per model its struct with pointers cleared, lateral table,
 * lat_code, lat_alt; then the shared wave table once), and a u64 checksum
 * of everything before it (FNV-1a's step on 64-bit words in four lanes: any
 * single changed word is detected). response_cache.h writes it
 * atomically (temporary file, fsync, rename), so a reader never sees a
 * partial file. */
#define ZM_RESPONSE_CACHE_VERSION 1
#define ZM_RESPONSE_CACHE_KEY_LEN 17 /* 16 hex digits and the NUL */

/* The key of n settings (1-64) of a condition as 16 hex digits. ZM_EINVAL
 * for a bad condition or count, ZM_ENOMEM. */
int zm_response_cache_key(const zm_ship *ship, int condition, const zm_engine_setting *settings,
                          int n, char key[ZM_RESPONSE_CACHE_KEY_LEN], zm_error *err);

/* The image of models[0..n-1], built for ship, condition and
 * settings[0..n-1] by one zm_response_build_set, in the format above:
 * *image (malloc'ed, the caller frees it) of *len bytes. ZM_EINVAL naming
 * `name` (the file it is for, in messages) if a model was built for
 * something else or they do not share a wave table; ZM_ENOMEM. */
int zm_response_encode(const zm_ship *ship, int condition, const zm_engine_setting *settings,
                       int n, zm_response *const *models, const char *name, unsigned char **image,
                       size_t *len, zm_error *err);

/* The models of ship, condition and settings[0..n-1] from an image of len
 * bytes into out[0..n-1] (destroy each with zm_response_destroy; they
 * refer to ship, which must outlive them). ZM_EPARSE with a message naming
 * `name` and the fault when the image is not one of ours (bad magic), of
 * another format version, written for other models (wrong key), truncated
 * or longer than declared, or fails its checksum; ZM_ENOMEM. On any
 * outcome but ZM_OK out[] is NULL. */
int zm_response_decode(const unsigned char *image, size_t len, const char *name,
                       const zm_ship *ship, int condition, const zm_engine_setting *settings, int n,
                       zm_response **out, zm_error *err);

#ifdef __cplusplus
}
#endif
#endif
