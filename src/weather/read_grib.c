/* GRIB1/GRIB2 reader (ecCodes): one message per field and step, grouped by
 * parameter and level into fields on the internal layout (weather_internal.h).
 * Parameters are fixed by the GRIB tables, so units need no guessing.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include "cftime.h"
#include "file_check.h"
#include "file_guard.h"
#include "weather_internal.h"

#include <eccodes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/types.h>

#include "zermelo/wind_profile.h"

#define PI 3.14159265358979323846
#define DEG_TO_RAD (PI / 180.0)
#define REF_HEIGHT_M 10.0
/* Wind levels above this are not near-surface winds (GFS has u/v at 1829 m
 * above sea); the power law would be meaningless there. */
#define MAX_WIND_HEIGHT_M 200.0
/* Sentinel set before decoding so that a real 9999 is not taken for missing. */
#define MISSING_SENTINEL 1.0e30

typedef struct grid_desc {
    long ni, nj;
    double lat_first, lat_last, lon_first, lon_last; /* degrees, as scanned */
    long i_neg, j_pos, j_consec;
    double di, dj; /* increments as encoded (NaN when not given) */
} grid_desc;

/* One message proposed for one role. */
typedef struct cand {
    int role;
    int prio;         /* lower is preferred within a role */
    long msgno;       /* 1-based message number in the file */
    off_t offset;     /* byte offset of the GRIB message holding the field */
    int sub;          /* field index inside a multi-field message */
    long param_id;
    long level;
    double height_m;  /* winds: height the values refer to (NaN: not a wind) */
    char short_name[32];
    char level_type[32];
    char units[32];
    char variable[128];
    const char *note; /* table-fixed interpretation, for the conversion text */
    double time_s;
    grid_desc grid;
    long member;   /* ensemble member number; -1: not an ensemble member */
    long ens_size; /* numberOfForecastsInEnsemble (0: not given) */
} cand;

typedef struct cand_list {
    cand *v;
    int n, cap;
} cand_list;

static int get_str(codes_handle *h, const char *key, char *buf, size_t n)
{
    size_t len = n;
    if (codes_get_string(h, key, buf, &len) != CODES_SUCCESS) {
        buf[0] = '\0';
        return -1;
    }
    buf[n - 1] = '\0';
    return 0;
}

static long get_long_or(codes_handle *h, const char *key, long dflt)
{
    long v;
    return codes_get_long(h, key, &v) == CODES_SUCCESS ? v : dflt;
}

static int known_short_name(const char *s)
{
    return s[0] != '\0' && strcmp(s, "~") != 0 && strcmp(s, "unknown") != 0;
}

/* Automatic role of a message from its parameter (ecCodes paramId, which
 * folds GRIB1 tables and GRIB2 discipline/category/number into one number:
 * ECMWF parameter database, codes.ecmwf.int/grib/param-db; WMO Manual on
 * Codes, WMO-No. 306 Vol. I.2, GRIB2 code table 4.2 discipline 10 and GRIB1
 * code table 2) and level. Returns the role or -1; *prio ranks
 * alternatives for the same role, *height_m is set for winds. */
static int auto_role(long pid, long edition, long centre, long table2, long iop,
                     const char *ltype, long level, int *prio, double *height_m,
                     const char **note)
{
    *prio = 0;
    *height_m = NAN;
    *note = NULL;
    /* met.no WAM GRIB1, local table 128 (centre 88, Oslo): 100 Hs, 107 mean
     * direction, as MET Norway's weatherapi wave GRIB files encode them
     * (docs/methods-weather.md, "GRIB parameters"). ecCodes reads table 128 as ECMWF's, so the
     * numbers are taken from indicatorOfParameter here. */
    if (edition == 1 && table2 == 128 && centre == 88) {
        if (iop == 100) {
            *note = "met.no local table 128 param 100 = Hs";
            return ZM_ROLE_HS;
        }
        if (iop == 107) {
            *note = "met.no local table 128 param 107 = wave direction (from)";
            return ZM_ROLE_WAVE_FROM;
        }
        return -1;
    }
    int wind = -1;
    double h = NAN;
    switch (pid) {
    case 140229: /* swh, GRIB2 10/0/3 (HTSGW) */
    case 3100:   /* GRIB1 WMO table 2 param 100 */
        return ZM_ROLE_HS;
    case 140232: /* mwp, GRIB2 10/0/15: WAM mean period from the -1 moment */
        *note = "mwp = Tm-1,0 (ECMWF parameter 140232: from the spectrum's -1 moment)";
        return ZM_ROLE_TM10;
    case 140220: return ZM_ROLE_T1;   /* mp1, first moment */
    case 140221: return ZM_ROLE_TM02; /* mp2, 10/0/28 */
    case 140231: return ZM_ROLE_TP;   /* pp1d, 10/0/34 */
    case 260234: /* perpw, 10/0/11 */
    case 3108:   /* GRIB1 param 108 */
        /* WW3's ww3_grib writes 1/fp under "primary wave mean period"
         * (NOAA-EMC/WW3 issue 835); NWW3 GRIB1 108 is the peak period
         * (NOAA NCEI, NWW3 multi_1 GRIB1 archive README: 100 Hs, 107 peak
         * direction, 108 peak period). */
        *prio = 1;
        *note = "PERPW = 1/fp, taken as Tp (NOAA-EMC/WW3#835)";
        return ZM_ROLE_TP;
    case 140230: return ZM_ROLE_WAVE_FROM; /* mwd, 10/0/14 */
    case 260233: /* dirpw, 10/0/10 */
    case 3107:   /* GRIB1 param 107 */
        *prio = 1;
        *note = "primary wave direction taken as mean direction";
        return ZM_ROLE_WAVE_FROM;
    case 151131: /* ocu, 10/1/2 */
    case 3049:   /* GRIB1 param 49 */
        *prio = (int)(level > 0 ? level : 0);
        return ZM_ROLE_CURRENT_U;
    case 151132:
    case 3050:
        *prio = (int)(level > 0 ? level : 0);
        return ZM_ROLE_CURRENT_V;
    case 165: wind = ZM_ROLE_WIND_U; h = 10.0; break;
    case 166: wind = ZM_ROLE_WIND_V; h = 10.0; break;
    case 228246: wind = ZM_ROLE_WIND_U; h = 100.0; break;
    case 228247: wind = ZM_ROLE_WIND_V; h = 100.0; break;
    case 131: wind = ZM_ROLE_WIND_U; break;
    case 132: wind = ZM_ROLE_WIND_V; break;
    default: return -1;
    }
    if (strcmp(ltype, "heightAboveGround") == 0)
        h = (double)level;
    else if (strcmp(ltype, "surface") == 0) {
        /* GFS-Wave tags its (10 m) forcing wind "surface" (level type 1,
         * "UGRD:surface" in NCEP's gfswave .idx inventories), GFS itself
         * "10 m above ground" (level type 103). */
        if (isnan(h)) {
            h = REF_HEIGHT_M;
            *note = "level \"surface\" taken as 10 m (GFS-Wave)";
        }
    } else
        return -1;
    if (!(h > 0.0 && h <= MAX_WIND_HEIGHT_M))
        return -1;
    *height_m = h;
    /* 10 m first, then "surface", then the height nearest 10 m. */
    if (h == REF_HEIGHT_M)
        *prio = *note ? 1 : 0;
    else
        *prio = 2 + (int)(100.0 * fabs(log(h / REF_HEIGHT_M)));
    return wind;
}

/* NCEP abbreviations users see in wgrib2/.idx listings, for overrides. */
static int alias_matches(const char *name, const char *sn)
{
    static const char *const map[][3] = {
        {"HTSGW", "swh", NULL}, {"UGRD", "u", "10u"},     {"VGRD", "v", "10v"},
        {"UOGRD", "ucurr", "ocu"}, {"VOGRD", "vcurr", "ocv"},
    };
    for (size_t k = 0; k < sizeof map / sizeof map[0]; k++)
        if (strcasecmp(name, map[k][0]) == 0)
            return strcmp(sn, map[k][1]) == 0 || (map[k][2] && strcmp(sn, map[k][2]) == 0);
    return 0;
}

/* A user's --var name for a message: its paramId, its shortName, an NCEP
 * alias, or the name forecast info shows for it (variable: "swh/140229",
 * "param100/table128"), so that what info lists can be given back. */
static int override_matches(const char *name, const char *sn, long pid, const char *variable)
{
    char num[32];
    snprintf(num, sizeof num, "%ld", pid);
    return strcmp(name, num) == 0 || (known_short_name(sn) && strcasecmp(name, sn) == 0) ||
           alias_matches(name, sn) || strcasecmp(name, variable) == 0;
}

static const char *override_for(const zm_forecast_options *opt, int role)
{
    if (!opt || !opt->overrides)
        return NULL;
    for (int k = 0; k < opt->noverrides; k++)
        if ((int)opt->overrides[k].role == role)
            return opt->overrides[k].name;
    return NULL;
}

/* Units the role needs, checked against the parameter's table units. */
static int units_fit(int role, const char *u)
{
    if (!known_short_name(u))
        return 1;
    switch (role) {
    case ZM_ROLE_HS: return strcmp(u, "m") == 0;
    case ZM_ROLE_T1:
    case ZM_ROLE_TM10:
    case ZM_ROLE_TM02:
    case ZM_ROLE_TP: return strcmp(u, "s") == 0;
    case ZM_ROLE_WAVE_FROM: return strncasecmp(u, "deg", 3) == 0;
    default: return strcmp(u, "m s**-1") == 0 || strcmp(u, "m/s") == 0;
    }
}

static const char *table_units(int role)
{
    switch (role) {
    case ZM_ROLE_HS: return "m";
    case ZM_ROLE_WAVE_FROM: return "degree true";
    case ZM_ROLE_T1:
    case ZM_ROLE_TM10:
    case ZM_ROLE_TM02:
    case ZM_ROLE_TP: return "s";
    default: return "m s**-1";
    }
}

static int push(cand_list *l, const cand *c)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 64;
        cand *v = realloc(l->v, (size_t)cap * sizeof *v);
        if (!v)
            return ZM_ENOMEM;
        l->v = v;
        l->cap = cap;
    }
    l->v[l->n++] = *c;
    return ZM_OK;
}

/* Grid and time of a message the router would use; rejects what it cannot. */
static int describe(codes_handle *h, const char *path, long msgno, cand *c, zm_error *err)
{
    char gt[64];
    get_str(h, "gridType", gt, sizeof gt);
    if (strcmp(gt, "regular_ll") != 0)
        return zm_error_set(err, ZM_EPARSE,
                            "%s: message %ld (%s): gridType %s is not supported, only "
                            "regular_ll (regrid first, e.g. cdo remapbil)",
                            path, msgno, c->variable, gt[0] ? gt : "unknown");
    if ((c->role == ZM_ROLE_WIND_U || c->role == ZM_ROLE_WIND_V ||
         c->role == ZM_ROLE_CURRENT_U || c->role == ZM_ROLE_CURRENT_V) &&
        get_long_or(h, "uvRelativeToGrid", 0) == 1)
        return zm_error_set(err, ZM_EPARSE,
                            "%s: message %ld (%s): vector components are relative to the "
                            "grid (uvRelativeToGrid = 1), not east/north",
                            path, msgno, c->variable);
    grid_desc *g = &c->grid;
    int bad = 0;
    bad |= codes_get_long(h, "Ni", &g->ni);
    bad |= codes_get_long(h, "Nj", &g->nj);
    bad |= codes_get_double(h, "latitudeOfFirstGridPointInDegrees", &g->lat_first);
    bad |= codes_get_double(h, "latitudeOfLastGridPointInDegrees", &g->lat_last);
    bad |= codes_get_double(h, "longitudeOfFirstGridPointInDegrees", &g->lon_first);
    bad |= codes_get_double(h, "longitudeOfLastGridPointInDegrees", &g->lon_last);
    g->i_neg = get_long_or(h, "iScansNegatively", 0);
    g->j_pos = get_long_or(h, "jScansPositively", 0);
    g->j_consec = get_long_or(h, "jPointsAreConsecutive", 0);
    g->di = g->dj = NAN;
    if (get_long_or(h, "ijDirectionIncrementGiven", 0)) {
        codes_get_double(h, "iDirectionIncrementInDegrees", &g->di);
        codes_get_double(h, "jDirectionIncrementInDegrees", &g->dj);
    }
    if (bad)
        return zm_error_set(err, ZM_EPARSE, "%s: message %ld (%s): grid keys unreadable", path,
                            msgno, c->variable);
    if (get_long_or(h, "alternativeRowScanning", 0) != 0)
        return zm_error_set(err, ZM_EPARSE,
                            "%s: message %ld (%s): alternativeRowScanning is not supported",
                            path, msgno, c->variable);
    if (g->ni < 2 || g->nj < 2)
        return zm_error_set(err, ZM_EPARSE, "%s: message %ld (%s): grid %ldx%ld is too small",
                            path, msgno, c->variable, g->ni, g->nj);
    /* a damaged Ni or Nj (4 bytes each in GRIB2) must not overflow the
     * field's int sizes: the counts must agree with the points coded */
    long npoints = get_long_or(h, "numberOfDataPoints", -1);
    if (g->ni > (1L << 24) || g->nj > (1L << 24) || (npoints >= 0 && g->ni * g->nj != npoints))
        return zm_error_set(err, ZM_EPARSE,
                            "%s: message %ld (%s): grid %ldx%ld disagrees with the message's %ld "
                            "points (damaged?)",
                            path, msgno, c->variable, g->ni, g->nj, npoints);
    if ((g->j_pos && g->lat_last <= g->lat_first) || (!g->j_pos && g->lat_last >= g->lat_first))
        return zm_error_set(err, ZM_EPARSE,
                            "%s: message %ld (%s): jScansPositively = %ld contradicts latitudes "
                            "%g -> %g",
                            path, msgno, c->variable, g->j_pos, g->lat_first, g->lat_last);
    long vd, vt;
    if (codes_get_long(h, "validityDate", &vd) || codes_get_long(h, "validityTime", &vt))
        return zm_error_set(err, ZM_EPARSE, "%s: message %ld (%s): no validityDate/Time", path,
                            msgno, c->variable);
    double day = (double)zm_days_from_civil(vd / 10000, (int)(vd / 100 % 100), (int)(vd % 100));
    c->time_s = day * 86400.0 + (double)(vt / 100) * 3600.0 + (double)(vt % 100) * 60.0;
    return ZM_OK;
}

/* Ensemble keys of a message: GRIB2 product definition templates 4.1 and
 * 4.11 (individual ensemble forecast; WMO Manual on Codes, WMO-No. 306 Vol.
 * I.2, section 4) carry perturbationNumber, typeOfEnsembleForecast (code
 * table 4.6: 0/1 unperturbed control, 2/3 perturbed) and
 * numberOfForecastsInEnsemble; deterministic templates (4.0, 4.8) have none
 * of them. GRIB1 members are ECMWF's local definition (MARS labelling,
 * dataType cf or pf, with perturbationNumber). The control is number 0 in
 * both ECMWF ENS (type cf, members 1-50 pf) and NCEP GEFS (gec00, gep01-30). */
static void ensemble_keys(codes_handle *h, long edition, cand *c)
{
    c->member = -1;
    c->ens_size = 0;
    if (codes_is_defined(h, "perturbationNumber") != 1)
        return;
    if (edition == 1) {
        char dt[16] = "";
        get_str(h, "dataType", dt, sizeof dt);
        if (strcmp(dt, "cf") != 0 && strcmp(dt, "pf") != 0)
            return;
    }
    c->member = get_long_or(h, "perturbationNumber", 0);
    c->ens_size = get_long_or(h, "numberOfForecastsInEnsemble", 0);
    /* one octet in both editions: 0..255 (255: missing, taken as a number) */
}

/* Reads message headers, proposes each usable message for its roles. */
static int scan(FILE *fp, const char *path, const zm_forecast_options *opt, cand_list *l,
                zm_error *err)
{
    long msgno = 0;
    int e = 0, sub = 0;
    off_t last = -1;
    codes_handle *h;
    while ((h = codes_handle_new_from_file(NULL, fp, PRODUCT_GRIB, &e)) != NULL) {
        msgno++;
        cand c;
        memset(&c, 0, sizeof c);
        c.msgno = msgno;
        codes_get_message_offset(h, &c.offset);
        sub = c.offset == last ? sub + 1 : 0;
        last = c.offset;
        c.sub = sub;
        c.param_id = get_long_or(h, "paramId", 0);
        c.level = get_long_or(h, "level", 0);
        get_str(h, "shortName", c.short_name, sizeof c.short_name);
        get_str(h, "typeOfLevel", c.level_type, sizeof c.level_type);
        get_str(h, "units", c.units, sizeof c.units);
        long edition = get_long_or(h, "edition", 2);
        long table2 = edition == 1 ? get_long_or(h, "table2Version", 0) : 0;
        long iop = edition == 1 ? get_long_or(h, "indicatorOfParameter", 0) : 0;
        long centre = get_long_or(h, "centre", 0);
        ensemble_keys(h, edition, &c);
        int prio;
        double height;
        const char *note;
        int role = auto_role(c.param_id, edition, centre, table2, iop, c.level_type, c.level,
                             &prio, &height, &note);
        if (known_short_name(c.short_name) && !(edition == 1 && table2 == 128 && centre == 88))
            snprintf(c.variable, sizeof c.variable, "%s/%ld", c.short_name, c.param_id);
        else
            snprintf(c.variable, sizeof c.variable, "param%ld/table%ld", iop, table2);
        int rc = ZM_OK;
        for (int r = 0; r < ZM_ROLE_COUNT && rc == ZM_OK; r++) {
            const char *ov = override_for(opt, r);
            int take;
            c.prio = prio;
            c.height_m = height;
            c.note = note;
            if (ov) {
                take = override_matches(ov, c.short_name, c.param_id, c.variable);
                if (take && r != role) {
                    /* A user's name outside our tables: no level preference,
                     * but a wind still needs its height. */
                    int pr2;
                    double h2;
                    const char *n2;
                    int r2 = auto_role(c.param_id, edition, centre, table2, iop, c.level_type,
                                       c.level, &pr2, &h2, &n2);
                    c.prio = 0;
                    int is_wind = r2 == ZM_ROLE_WIND_U || r2 == ZM_ROLE_WIND_V;
                    c.height_m = is_wind ? h2 : (double)NAN;
                    c.note = "named by the user";
                    if ((r == ZM_ROLE_WIND_U || r == ZM_ROLE_WIND_V) && isnan(c.height_m))
                        c.height_m = REF_HEIGHT_M;
                }
            } else
                take = (r == role);
            if (!take)
                continue;
            c.role = r;
            if (!units_fit(r, c.units)) {
                rc = zm_error_set(err, ZM_EPARSE,
                                  "%s: message %ld: %s has units '%s', role %s needs %s", path,
                                  msgno, c.variable, c.units, zm_field_role_name((zm_field_role)r),
                                  table_units(r));
                break;
            }
            rc = describe(h, path, msgno, &c, err);
            if (rc == ZM_OK && (rc = push(l, &c)) != ZM_OK)
                zm_error_set(err, rc, "%s: out of memory", path);
        }
        codes_handle_delete(h);
        if (rc != ZM_OK)
            return rc;
    }
    if (e != CODES_SUCCESS)
        return zm_error_set(err, ZM_EIO,
                            "%s: truncated or corrupt GRIB after message %ld (ecCodes: %s)", path,
                            msgno, codes_get_error_message(e));
    if (msgno == 0)
        return zm_error_set(err, ZM_EPARSE, "%s: no GRIB message found", path);
    return ZM_OK;
}

/* The same parameter and level, of any ensemble member. */
static int same_param(const cand *a, const cand *b)
{
    return a->param_id == b->param_id && a->level == b->level &&
           strcmp(a->level_type, b->level_type) == 0 && strcmp(a->variable, b->variable) == 0;
}

static int same_grid(const grid_desc *a, const grid_desc *b)
{
    return a->ni == b->ni && a->nj == b->nj && a->lat_first == b->lat_first &&
           a->lat_last == b->lat_last && a->lon_first == b->lon_first &&
           a->lon_last == b->lon_last && a->i_neg == b->i_neg && a->j_pos == b->j_pos &&
           a->j_consec == b->j_consec;
}

static int by_time(const void *pa, const void *pb)
{
    const cand *a = pa, *b = pb;
    if (a->time_s != b->time_s)
        return a->time_s < b->time_s ? -1 : 1;
    return a->msgno < b->msgno ? -1 : (a->msgno > b->msgno);
}

static double wrap180(double lon)
{
    double x = fmod(lon + 180.0, 360.0);
    if (x < 0)
        x += 360.0;
    return x - 180.0;
}

/* Output box: rows j0.. of the ascending grid, columns i0.. (modulo nlon
 * when periodic) from the west edge. */
typedef struct box {
    double lat_s, dlat, lon_w, dlon;
    long nlat_all, nlon_all; /* grid size after dropping a duplicate seam column */
    int periodic_all;
    long j0, nj, i0, ni;
    int periodic; /* the box wraps the whole globe */
} box;

static int region_is_all(const zm_region *r)
{
    return !r || !(r->lat_min_deg < r->lat_max_deg);
}

static int make_box(const grid_desc *g, const zm_region *reg, const char *path, const cand *c,
                    box *b, zm_error *err)
{
    double span = g->i_neg ? g->lon_first - g->lon_last : g->lon_last - g->lon_first;
    span = fmod(span, 360.0);
    if (span <= 0)
        span += 360.0;
    double dlon = span / (double)(g->ni - 1);
    b->lon_w = wrap180(g->i_neg ? g->lon_last : g->lon_first);
    b->nlon_all = g->ni;
    b->periodic_all = 0;
    /* GRIB1 stores millidegrees, so compare with a fraction of a cell. */
    if (fabs((double)g->ni * dlon - 360.0) < 0.1 * dlon) {
        b->periodic_all = 1;
        dlon = 360.0 / (double)g->ni;
    } else if (fabs((double)(g->ni - 1) * dlon - 360.0) < 0.1 * dlon) {
        b->periodic_all = 1; /* last column repeats the first */
        b->nlon_all = g->ni - 1;
        dlon = 360.0 / (double)b->nlon_all;
    }
    b->dlon = dlon;
    b->lat_s = g->j_pos ? g->lat_first : g->lat_last;
    b->dlat = fabs(g->lat_last - g->lat_first) / (double)(g->nj - 1);
    b->nlat_all = g->nj;
    if (region_is_all(reg)) {
        b->j0 = 0;
        b->nj = b->nlat_all;
        b->i0 = 0;
        b->ni = b->nlon_all;
        b->periodic = b->periodic_all;
        return ZM_OK;
    }
    const double eps = 1e-6;
    long j0 = (long)floor((reg->lat_min_deg - b->lat_s) / b->dlat + eps);
    long j1 = (long)ceil((reg->lat_max_deg - b->lat_s) / b->dlat - eps);
    if (j0 < 0)
        j0 = 0;
    if (j1 > b->nlat_all - 1)
        j1 = b->nlat_all - 1;
    double a = reg->lon_min_deg, z = reg->lon_max_deg;
    if (z < a)
        z += 360.0;
    long i0 = 0, i1 = -1;
    b->periodic = 0;
    if (b->periodic_all) {
        i0 = (long)floor((a - b->lon_w) / dlon + eps);
        i1 = (long)ceil((z - b->lon_w) / dlon - eps);
        if (i1 - i0 + 1 >= b->nlon_all || z - a >= 360.0) {
            i0 = 0;
            i1 = b->nlon_all - 1;
            b->periodic = 1;
        }
    } else {
        /* Shift the region by whole turns onto the grid's span. */
        double east = b->lon_w + (double)(b->nlon_all - 1) * dlon;
        for (int k = -2; k <= 2; k++) {
            double as = a + 360.0 * k, zs = z + 360.0 * k;
            if (zs < b->lon_w || as > east)
                continue;
            i0 = (long)floor((as - b->lon_w) / dlon + eps);
            i1 = (long)ceil((zs - b->lon_w) / dlon - eps);
            if (i0 < 0)
                i0 = 0;
            if (i1 > b->nlon_all - 1)
                i1 = b->nlon_all - 1;
            break;
        }
    }
    if (j1 < j0 || i1 < i0)
        return zm_error_set(err, ZM_ERANGE,
                            "%s: %s: region lat %g..%g, lon %g..%g lies outside the grid (lat "
                            "%g..%g, lon %g..%g)",
                            path, c->variable, reg->lat_min_deg, reg->lat_max_deg,
                            reg->lon_min_deg, reg->lon_max_deg, b->lat_s,
                            b->lat_s + (double)(b->nlat_all - 1) * b->dlat, b->lon_w,
                            b->lon_w + (double)(b->nlon_all - 1) * dlon);
    b->j0 = j0;
    b->nj = j1 - j0 + 1;
    b->i0 = i0;
    b->ni = i1 - i0 + 1;
    return ZM_OK;
}

/* Index in the decoded values of ascending row j, west-to-east column i. */
static size_t value_index(const grid_desc *g, long j, long i)
{
    long r = g->j_pos ? j : g->nj - 1 - j;
    long q = g->i_neg ? g->ni - 1 - i : i;
    return (size_t)(g->j_consec ? q * g->nj + r : r * g->ni + q);
}

/* Decodes the chosen messages of one role into a field. */
/* The factor from the message's values to f's (degrees to rad, a wind
 * height to 10 m), with f->conversion saying what it is. */
static double value_conversion(zm_field *f, const cand *m0, const char *path, zm_warnings *warn)
{
    double scale = 1.0;
    char conv[160] = "";
    const char *note = m0->note;
    if (f->role == ZM_ROLE_WAVE_FROM) {
        scale = DEG_TO_RAD;
        snprintf(conv, sizeof conv, "degree -> rad%s%s", note ? "; " : "", note ? note : "");
    } else if ((f->role == ZM_ROLE_WIND_U || f->role == ZM_ROLE_WIND_V) &&
               m0->height_m != REF_HEIGHT_M) {
        scale = zm_wind_height_factor(m0->height_m, REF_HEIGHT_M);
        snprintf(conv, sizeof conv, "%g m -> 10 m (1/7 power law, ISO 15016:2015)",
                 m0->height_m);
        zm_warn(warn, "%s: %s at %g m converted to 10 m with the 1/7 power law", path,
                m0->variable, m0->height_m);
    } else if (note)
        snprintf(conv, sizeof conv, "%s", note);
    else
        snprintf(conv, sizeof conv, "none (GRIB table units)");
    snprintf(f->conversion, sizeof f->conversion, "%s", conv);
    return scale;
}

static int build_field(FILE *fp, const char *path, const zm_forecast_options *opt, cand *m,
                       int n, zm_field *f, zm_warnings *warn, zm_error *err)
{
    qsort(m, (size_t)n, sizeof *m, by_time);
    for (int k = 1; k < n; k++) {
        if (m[k].time_s == m[k - 1].time_s)
            return zm_error_set(err, ZM_EPARSE,
                                "%s: messages %ld and %ld both give %s at the same valid "
                                "time (duplicate step; time axis not strictly increasing)",
                                path, m[k - 1].msgno, m[k].msgno, m[k].variable);
        if (!same_grid(&m[k].grid, &m[0].grid))
            return zm_error_set(err, ZM_EPARSE,
                                "%s: message %ld (%s) has a different grid than message %ld",
                                path, m[k].msgno, m[k].variable, m[0].msgno);
    }
    const zm_region *reg = opt ? &opt->region : NULL;
    int k0 = 0, k1 = n - 1;
    if (reg && reg->t_end_s > reg->t_start_s) {
        /* Keep the steps that bracket the window, for time interpolation. */
        for (int k = 0; k < n; k++)
            if (m[k].time_s <= reg->t_start_s)
                k0 = k;
        for (int k = n - 1; k >= 0; k--)
            if (m[k].time_s >= reg->t_end_s)
                k1 = k;
        if (k1 < k0)
            k1 = k0;
    }
    box b = {0};
    int rc = make_box(&m[0].grid, reg, path, &m[0], &b, err);
    if (rc)
        return rc;

    /* Some writers (zyGrib's GFS subsets) encode a wrong increment; the
     * first/last points are then the better evidence. */
    const grid_desc *g = &m[0].grid;
    if (fabs(g->dj - b.dlat) > 1e-3 * b.dlat + 1e-3 || fabs(g->di - b.dlon) > 1e-3 * b.dlon + 1e-3)
        zm_warn(warn,
                "%s: %s: encoded increments %g/%g deg disagree with the first/last points; "
                "using %g/%g deg",
                path, m[0].variable, g->di, g->dj, b.dlon, b.dlat);

    memset(f, 0, sizeof *f);
    f->role = (zm_field_role)m[0].role;
    snprintf(f->file, sizeof f->file, "%s", path);
    snprintf(f->variable, sizeof f->variable, "%s", m[0].variable);
    snprintf(f->units, sizeof f->units, "%s",
             known_short_name(m[0].units) ? m[0].units : table_units(m[0].role));
    f->nt = k1 - k0 + 1;
    f->nlat = (int)b.nj;
    f->nlon = (int)b.ni;
    f->lat0_deg = b.lat_s + (double)b.j0 * b.dlat;
    f->dlat_deg = b.dlat;
    f->lon0_deg = wrap180(b.lon_w + (double)b.i0 * b.dlon);
    f->dlon_deg = b.dlon;
    f->periodic = b.periodic;
    size_t plane = (size_t)f->nlat * (size_t)f->nlon;
    f->time_s = malloc((size_t)f->nt * sizeof *f->time_s);
    if (!f->time_s)
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    for (int k = k0; k <= k1; k++)
        f->time_s[k - k0] = m[k].time_s;
    /* the corridor's rows (forecast.h): each message is decoded into one
     * step's box, of which only the rows' intervals are kept */
    if ((rc = zm_field_rows_init(f, opt ? opt->corridor : NULL, err)) != ZM_OK) {
        zm_field_free(f);
        return rc;
    }
    f->data = zm_field_data_alloc((f->nvalues ? f->nvalues : 1) * sizeof *f->data);
    float *step_box = malloc(plane * sizeof *step_box);
    size_t npts = (size_t)m[0].grid.ni * (size_t)m[0].grid.nj;
    double *vals = malloc(npts * sizeof *vals);
    if (!f->data || !vals || !step_box) {
        free(vals);
        free(step_box);
        zm_field_free(f);
        return zm_error_set(err, ZM_ENOMEM, "%s: %s: out of memory for %d x %d x %d values",
                            path, m[0].variable, f->nt, f->nlat, f->nlon);
    }

    double scale = value_conversion(f, &m[0], path, warn);

    size_t nan_count = 0;
    for (int k = k0; k <= k1 && rc == ZM_OK; k++) {
        int e = 0;
        codes_handle *h = NULL;
        if (fseeko(fp, m[k].offset, SEEK_SET) == 0) {
            codes_grib_multi_support_reset_file(NULL, fp);
            for (int s = 0; s <= m[k].sub; s++) {
                if (h)
                    codes_handle_delete(h);
                h = codes_handle_new_from_file(NULL, fp, PRODUCT_GRIB, &e);
                if (!h)
                    break;
            }
        }
        if (!h) {
            rc = zm_error_set(err, ZM_EIO, "%s: message %ld (%s) cannot be re-read (%s)", path,
                              m[k].msgno, m[k].variable, codes_get_error_message(e));
            break;
        }
        int check = get_long_or(h, "bitmapPresent", 0) != 0 ||
                    get_long_or(h, "missingValueManagementUsed", 0) != 0;
        codes_set_double(h, "missingValue", MISSING_SENTINEL);
        double missing = MISSING_SENTINEL;
        codes_get_double(h, "missingValue", &missing);
        size_t len = npts;
        e = codes_get_double_array(h, "values", vals, &len);
        codes_handle_delete(h);
        if (e != CODES_SUCCESS || len != npts) {
            rc = zm_error_set(err, ZM_EPARSE,
                              "%s: message %ld (%s): values cannot be decoded (%s)", path,
                              m[k].msgno, m[k].variable, codes_get_error_message(e));
            break;
        }
        float *out = step_box;
        for (long j = 0; j < b.nj; j++)
            for (long i = 0; i < b.ni; i++) {
                long src_i = (b.i0 + i) % b.nlon_all;
                if (src_i < 0)
                    src_i += b.nlon_all;
                double v = vals[value_index(&m[k].grid, b.j0 + j, src_i)];
                /* Missing points come back as missingValue with a bitmap
                 * (and with GRIB2 complex packing's missing management). */
                if (check && v == missing)
                    v = NAN;
                if (!isfinite(v))
                    out[(size_t)j * (size_t)b.ni + (size_t)i] = NAN;
                else
                    out[(size_t)j * (size_t)b.ni + (size_t)i] = (float)(v * scale);
            }
        nan_count += zm_field_store_plane(f, k - k0, step_box);
    }
    free(vals);
    free(step_box);
    if (rc != ZM_OK) {
        zm_field_free(f);
        return rc;
    }
    f->missing_share = f->nvalues ? (double)nan_count / (double)f->nvalues : 1.0;
    return ZM_OK;
}

/* The distinct member numbers of the candidates of best's parameter
 * (-1 for deterministic messages), ascending, into keys[0..max-1]; with
 * best NULL, of every candidate. Returns how many there are. */
static int distinct_members(const cand_list *l, const cand *best, int *keys, int max)
{
    int n = 0;
    long seen[ZM_MAX_MEMBERS + 1];
    for (int k = 0; k < l->n; k++) {
        if (best && (l->v[k].role != best->role || !same_param(&l->v[k], best)))
            continue;
        int dup = 0;
        for (int q = 0; q < n && !dup; q++)
            dup = seen[q] == l->v[k].member;
        if (!dup && n <= ZM_MAX_MEMBERS)
            seen[n++] = l->v[k].member;
    }
    for (int a = 1; a < n; a++) /* insertion sort: n is small */
        for (int b = a; b > 0 && seen[b] < seen[b - 1]; b--) {
            long t = seen[b];
            seen[b] = seen[b - 1];
            seen[b - 1] = t;
        }
    for (int q = 0; q < n && q < max; q++)
        keys[q] = (int)seen[q];
    return n;
}

/* Which members of best's parameter to build (forecast.h, zm_forecast_open;
 * zermelo/ensemble.h): every one with ZM_MEMBERS_ALL, the one asked with
 * ZM_MEMBERS_ONE (and deterministic messages); else the
 * deterministic messages if the file has them, the one member if there is
 * one, the control (number 0, with a warning, once per file) among several;
 * several members without a control are refused, naming them. */
static int member_keys(const cand_list *l, const cand *best, const zm_forecast_options *opt,
                       const char *path, int *keys, int *nk, int *warned, zm_warnings *warn,
                       zm_error *err)
{
    int n = distinct_members(l, best, keys, ZM_MAX_MEMBERS);
    if (n > ZM_MAX_MEMBERS)
        return zm_error_set(err, ZM_ERANGE, "%s: %s: more than %d ensemble members", path,
                            best->variable, ZM_MAX_MEMBERS);
    *nk = n;
    if (opt && opt->members == ZM_MEMBERS_ONE) { /* that member, or the deterministic ones */
        int m = 0;
        for (int q = 0; q < n; q++)
            if (keys[q] < 0 || keys[q] == opt->member)
                keys[m++] = keys[q];
        *nk = m;
        return ZM_OK;
    }
    if ((opt && opt->members == ZM_MEMBERS_ALL) || n == 1)
        return ZM_OK;
    char list[160];
    zm_members_text(keys[0] < 0 ? keys + 1 : keys, keys[0] < 0 ? n - 1 : n, list, sizeof list);
    if (keys[0] < 0) { /* deterministic messages beside members */
        *nk = 1;
        return ZM_OK;
    }
    if (keys[0] != 0 && opt && opt->members == ZM_MEMBERS_FIRST) {
        if (!*warned)
            zm_warn(warn, "%s holds ensemble members %s and no control: using member %d", path,
                    list, keys[0]);
        *warned = 1;
        *nk = 1;
        return ZM_OK;
    }
    if (keys[0] != 0)
        return zm_error_set(err, ZM_EPARSE,
                            "%s: %s: the file holds ensemble members %s and no control forecast "
                            "(number 0): choose a member (forecast sample --member K; "
                            "zm_ensemble_open)",
                            path, best->variable, list);
    if (!*warned)
        zm_warn(warn,
                "%s holds an ensemble (members %s): using the control forecast, member 0 (choose "
                "another with --member K)",
                path, list);
    *warned = 1;
    *nk = 1;
    return ZM_OK;
}

/* ecCodes' failed assertions: without a handler ecCodes aborts the
 * process. In the guarded child (file_guard.h) the message becomes the
 * answer "FILE is damaged: the reader failed an internal check: ..." and the
 * child ends; elsewhere it is kept, and the read fails with it (ecCodes
 * carries on after calling the handler, at its own risk). */
static char assert_msg[200];
static volatile int asserted;

static void on_codes_assertion(const char *msg)
{
    zm_guard_child_fail(msg); /* does not return in a guarded child */
    if (!asserted)
        snprintf(assert_msg, sizeof assert_msg, "%s", msg ? msg : "(no message)");
    asserted = 1;
}

int zm_read_grib(const char *path, const zm_forecast_options *opt, zm_field **fields,
                 int *nfields, zm_warnings *warn, zm_error *err)
{
    if (!path || !fields || !nfields)
        return zm_error_set(err, ZM_EINVAL, "zm_read_grib: NULL argument");
    *fields = NULL;
    *nfields = 0;
    /* lengths, sections and end markers before ecCodes trusts them */
    int rc0 = zm_check_grib(path, err);
    if (rc0 != ZM_OK)
        return rc0;
    codes_set_codes_assertion_failed_proc(on_codes_assertion);
    asserted = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return zm_error_set(err, ZM_EIO, "%s: cannot open: %s", path, strerror(errno));
    cand_list l = {NULL, 0, 0};
    zm_field *out = NULL;
    int nout = 0;
    /* GRIB2 messages may hold several fields (GFS packs 10u and 10v into
     * one); ecCodes splits them only in multi-field mode. */
    codes_grib_multi_support_on(NULL);
    int rc = scan(fp, path, opt, &l, err);
    int cap = ZM_ROLE_COUNT * (distinct_members(&l, NULL, NULL, 0) + 1);
    cand *sel = rc == ZM_OK && l.n > 0 ? malloc((size_t)l.n * sizeof *sel) : NULL;
    if (rc == ZM_OK && l.n > 0 && (!sel || !(out = calloc((size_t)cap, sizeof *out))))
        rc = zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    int warned = 0, nskipped = 0;
    for (int r = 0; r < ZM_ROLE_COUNT && rc == ZM_OK && l.n > 0; r++) {
        const cand *best = NULL;
        for (int k = 0; k < l.n; k++)
            if (l.v[k].role == r && (!best || l.v[k].prio < best->prio))
                best = &l.v[k];
        if (!best)
            continue;
        for (int k = 0; k < l.n; k++)
            if (l.v[k].role == r && !same_param(&l.v[k], best) && l.v[k].prio == best->prio &&
                l.v[k].member == best->member)
                zm_warn(warn, "%s: %s: took %s, ignored %s", path,
                        zm_field_role_name((zm_field_role)r), best->variable, l.v[k].variable);
        int keys[ZM_MAX_MEMBERS], nk = 0;
        rc = member_keys(&l, best, opt, path, keys, &nk, &warned, warn, err);
        nskipped += rc == ZM_OK && nk == 0; /* another member's (ZM_MEMBERS_ONE) */
        for (int q = 0; q < nk && rc == ZM_OK && nout < cap; q++) {
            int n = 0;
            long ens_size = 0;
            for (int k = 0; k < l.n; k++)
                if (l.v[k].role == r && same_param(&l.v[k], best) && l.v[k].member == keys[q]) {
                    sel[n++] = l.v[k];
                    ens_size = l.v[k].ens_size;
                }
            rc = build_field(fp, path, opt, sel, n, &out[nout], warn, err);
            if (rc == ZM_OK) {
                out[nout].in_ensemble = keys[q] >= 0;
                out[nout].member = keys[q] >= 0 ? keys[q] : 0;
                out[nout].ensemble_size = keys[q] >= 0 ? (int)ens_size : 0;
                nout++;
            }
        }
    }
    free(sel);
    free(l.v);
    codes_grib_multi_support_reset_file(NULL, fp);
    codes_grib_multi_support_off(NULL);
    fclose(fp);
    if (asserted && rc == ZM_OK)
        rc = zm_error_set(err, ZM_EDAMAGED, "%s is damaged: ecCodes failed an internal check: %s",
                          path, assert_msg);
    if (rc != ZM_OK) {
        for (int k = 0; k < nout; k++)
            zm_field_free(&out[k]);
        free(out);
        return rc;
    }
    if (nout == 0) {
        free(out);
        out = NULL;
        if (nskipped == 0)
            zm_warn(warn, "%s: no wave, wind or current parameter found", path);
    }
    *fields = out;
    *nfields = nout;
    return ZM_OK;
}

/* ecCodes parses its definition files (the tables and concepts behind
 * shortName and paramId) on first use in a process: 150-260 ms here. The
 * guard reads each file in a child forked from this process, which would
 * parse them again per file; parsed once here, before the first fork, the
 * children inherit them (measured on 20 ECMWF step files: 3.3 s of CPU ->
 * 2.3 s). The concepts of ECMWF (centre 98) and NCEP (7) are loaded, for
 * the product templates of deterministic and ensemble forecasts (4.0, 4.1,
 * 4.8, 4.11) and the parameters of winds (discipline 0, category 2), waves
 * (10/0) and currents (10/1), with the keys the scan reads: the ensemble
 * templates and the wave tables were otherwise parsed in every child
 * (strace: template.4.1.def, tables 4.1.10, 4.2.10.0, units.def per ECMWF
 * ENS file; parsing them, grib_yylex and the reads under it, was 5-6 % of
 * a child's profile samples). (Tables are per GRIB2
 * tablesVersion: those of the sample's version are loaded here.)
 * Called by the container before each GRIB read (forecast.c, ensemble.c). */
static void warm_up_keys(codes_handle *h)
{
    static const char *const longs[] = {"paramId",
                                        "level",
                                        "perturbationNumber",
                                        "numberOfForecastsInEnsemble",
                                        "validityDate",
                                        "validityTime",
                                        "Ni",
                                        "bitmapPresent"};
    static const char *const strs[] = {"shortName", "typeOfLevel", "units", "gridType",
                                       "stepUnits"};
    for (size_t k = 0; k < sizeof longs / sizeof longs[0]; k++) {
        long v;
        (void)codes_get_long(h, longs[k], &v);
    }
    for (size_t k = 0; k < sizeof strs / sizeof strs[0]; k++) {
        char buf[64];
        size_t n = sizeof buf;
        (void)codes_get_string(h, strs[k], buf, &n);
    }
}

void zm_grib_warm_up(void)
{
    static int done;
    if (done)
        return;
    done = 1;
    codes_handle *h = codes_grib_handle_new_from_samples(NULL, "GRIB2");
    if (!h)
        return;
    static const long centres[] = {98, 7}, templates[] = {0, 1, 8, 11};
    static const long params[][2] = {{0, 2}, {10, 0}, {10, 1}}; /* discipline, category */
    for (size_t c = 0; c < sizeof centres / sizeof centres[0]; c++) {
        if (codes_set_long(h, "centre", centres[c]) != 0)
            continue;
        warm_up_keys(h);
        for (size_t t = 0; t < sizeof templates / sizeof templates[0]; t++) {
            if (codes_set_long(h, "productDefinitionTemplateNumber", templates[t]) != 0)
                continue;
            for (size_t q = 0; q < sizeof params / sizeof params[0]; q++) {
                /* parsed afresh (a clone): a set key does not load the
                 * code tables a message of that discipline needs */
                if (codes_set_long(h, "discipline", params[q][0]) != 0 ||
                    codes_set_long(h, "parameterCategory", params[q][1]) != 0)
                    continue;
                codes_handle *k = codes_handle_clone(h);
                if (k) {
                    warm_up_keys(k);
                    codes_handle_delete(k);
                }
            }
        }
    }
    codes_handle_delete(h);
}
