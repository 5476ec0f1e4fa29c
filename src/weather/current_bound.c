/* Where the current is strong: the largest |u| and |v| of a current field
 * over all its times, by tiles of the field's grid, for a bound of the
 * current speed that sampling can give in a region (the router's local A*
 * bound; zm_forecast_max_current_in in forecast.h).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>

#include "weather_internal.h"

int zm_current_tiles_build(const zm_field *f, zm_current_tiles *t)
{
    t->tnlat = (f->nlat + ZM_CURRENT_TILE - 1) / ZM_CURRENT_TILE;
    t->tnlon = (f->nlon + ZM_CURRENT_TILE - 1) / ZM_CURRENT_TILE;
    t->amax = calloc((size_t)t->tnlat * (size_t)t->tnlon, sizeof *t->amax);
    if (!t->amax)
        return ZM_ENOMEM;
    const float *d = f->data;
    for (int k = 0; k < f->nt; k++)
        for (int j = 0; j < f->nlat; j++) {
            size_t row = (size_t)k * (size_t)f->nlat + (size_t)j;
            int i0 = 0, n = f->nlon;
            size_t off = row * (size_t)f->nlon;
            if (f->rows) {
                i0 = f->rows[row].i0;
                n = f->rows[row].n;
                off = f->rows[row].off;
            }
            float *tr = t->amax + (size_t)(j / ZM_CURRENT_TILE) * (size_t)t->tnlon;
            for (int m = 0; m < n; m++) {
                int i = (i0 + m) % f->nlon;
                float a = fabsf(d[off + (size_t)m]);
                if (a > tr[i / ZM_CURRENT_TILE]) /* NaN compares false: skipped */
                    tr[i / ZM_CURRENT_TILE] = a;
            }
        }
    return ZM_OK;
}

/* The columns i0..i1 (in cells east of the field's lon0, any integers)
 * folded onto the field's columns: the tiles' maximum over them into *m. */
static void tile_columns(const zm_current_tiles *t, const zm_field *f, const float *tr, long i0,
                         long i1, float *m)
{
    if (f->periodic) {
        if (i1 - i0 + 1 >= f->nlon) {
            i0 = 0;
            i1 = f->nlon - 1;
        }
        for (long i = i0; i <= i1; i++) {
            long w = ((i % f->nlon) + f->nlon) % f->nlon;
            if (tr[w / ZM_CURRENT_TILE] > *m)
                *m = tr[w / ZM_CURRENT_TILE];
        }
        return;
    }
    if (i0 < 0)
        i0 = 0;
    if (i1 > f->nlon - 1)
        i1 = f->nlon - 1;
    for (long c = i0 / ZM_CURRENT_TILE; i0 <= i1 && c <= i1 / ZM_CURRENT_TILE; c++)
        if (tr[c] > *m)
            *m = tr[c];
    (void)t;
}

float zm_current_tiles_max(const zm_current_tiles *t, const zm_field *f, double lat_min,
                           double lat_max, double lon_min, double lon_max)
{
    /* every node whose cell a point of the box lies in: one cell beyond
     * the box's cells either way */
    long j0 = (long)floor((lat_min - f->lat0_deg) / f->dlat_deg) - 1;
    long j1 = (long)ceil((lat_max - f->lat0_deg) / f->dlat_deg) + 1;
    if (j0 < 0)
        j0 = 0;
    if (j1 > f->nlat - 1)
        j1 = f->nlat - 1;
    float m = 0;
    for (long tj = j0 / ZM_CURRENT_TILE; j0 <= j1 && tj <= j1 / ZM_CURRENT_TILE; tj++) {
        const float *tr = t->amax + (size_t)tj * (size_t)t->tnlon;
        /* the box's longitudes and their turns east and west (a regional
         * grid may hold the box at lon +- 360) */
        for (int turn = -1; turn <= 1; turn++) {
            double a = lon_min + 360.0 * turn, b = lon_max + 360.0 * turn;
            long i0 = (long)floor((a - f->lon0_deg) / f->dlon_deg) - 1;
            long i1 = (long)ceil((b - f->lon0_deg) / f->dlon_deg) + 1;
            if (f->periodic) {
                if (turn == 0)
                    tile_columns(t, f, tr, i0, i1, &m);
            } else if (i1 >= 0 && i0 <= f->nlon - 1)
                tile_columns(t, f, tr, i0, i1, &m);
        }
    }
    return m;
}
