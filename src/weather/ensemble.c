/* Ensemble forecasts: the members' fields of every file distributed into one
 * forecast per member, deterministic files in one shared forecast, members
 * lacking a step or a role reported (zermelo/ensemble.h); and the rule by
 * which zm_forecast_open takes the control of an ensemble file.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "file_guard.h"
#include "weather_internal.h"
#include "zermelo/ensemble.h"

typedef struct member {
    int number;
    zm_forecast *fc;
    const char **files; /* pointers into zm_ensemble.paths */
    int nfiles;
} member;

struct zm_ensemble {
    member *m;
    int n;
    int cap; /* members allocated */
    int stated;
    zm_forecast *shared;
    char **paths;
    int npaths;
};

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* The distinct times (sorted, into t; returns how many) of role r's
 * ensemble fields, of member `number` only when only_one. */
static size_t role_times(const zm_field *all, int nall, int r, int only_one, int number, double *t)
{
    size_t n = 0;
    for (int i = 0; i < nall; i++)
        if (all[i].in_ensemble && (int)all[i].role == r && (!only_one || all[i].member == number))
            for (int s = 0; s < all[i].nt; s++)
                t[n++] = all[i].time_s[s];
    qsort(t, n, sizeof *t, cmp_double);
    size_t u = 0;
    for (size_t k = 0; k < n; k++)
        if (u == 0 || t[k] != t[u - 1])
            t[u++] = t[k];
    return u;
}

static void utc(double t_s, char *buf, size_t len)
{
    time_t tt = (time_t)floor(t_s);
    struct tm tmv;
    gmtime_r(&tt, &tmv);
    strftime(buf, len, "%Y-%m-%dT%H:%MZ", &tmv);
}

/* Each member's steps of role r against the union of all members' steps:
 * the first a member lacks is ZM_EPARSE (a warning, one per member and
 * role, with ZM_ENSEMBLE_ALLOW_GAPS) naming member, role, time and the file
 * another member has that step from. */
static int check_role(const zm_field *all, int nall, int r, const int *nums, int k, int flags,
                      zm_warnings *warn, zm_error *err)
{
    size_t total = 0;
    for (int i = 0; i < nall; i++)
        if (all[i].in_ensemble && (int)all[i].role == r)
            total += (size_t)all[i].nt;
    if (total == 0)
        return ZM_OK;
    double *u = malloc(total * sizeof *u), *mt = malloc(total * sizeof *mt);
    int rc = ZM_OK;
    if (!u || !mt)
        rc = zm_error_set(err, ZM_ENOMEM, "ensemble: out of memory");
    size_t nu = rc == ZM_OK ? role_times(all, nall, r, 0, 0, u) : 0;
    for (int q = 0; q < k && rc == ZM_OK; q++) {
        size_t nm = role_times(all, nall, r, 1, nums[q], mt), a = 0, b = 0;
        if (nm == nu)
            continue; /* a subset of u as large as u */
        while (a < nu && b < nm && u[a] == mt[b])
            a++, b++;
        const zm_field *o = NULL; /* a field of another member with step u[a] */
        for (int i = 0; i < nall && !o; i++)
            if (all[i].in_ensemble && (int)all[i].role == r && all[i].member != nums[q])
                for (int s = 0; s < all[i].nt && !o; s++)
                    if (all[i].time_s[s] == u[a])
                        o = &all[i];
        char when[32];
        utc(u[a], when, sizeof when);
#define GAP_FMT "ensemble member %d has no %s at %s%s: member %d has it, from %s"
        const char *none = nm ? "" : " (nor at any time)";
        if (!(flags & ZM_ENSEMBLE_ALLOW_GAPS))
            rc =
                zm_error_set(err, ZM_EPARSE, GAP_FMT, nums[q], zm_field_role_name((zm_field_role)r),
                             when, none, o ? o->member : -1, o ? o->file : "?");
        else
            zm_warn(warn, GAP_FMT, nums[q], zm_field_role_name((zm_field_role)r), when, none,
                    o ? o->member : -1, o ? o->file : "?");
#undef GAP_FMT
    }
    free(u);
    free(mt);
    return rc;
}

static int by_first_time(const void *pa, const void *pb)
{
    const zm_field *a = pa, *b = pb;
    if (a->role != b->role)
        return (a->role > b->role) - (a->role < b->role);
    return (a->time_s[0] > b->time_s[0]) - (a->time_s[0] < b->time_s[0]);
}

static int stackable(const zm_field *a, const zm_field *b)
{
    return a->role == b->role && strcmp(a->variable, b->variable) == 0 && a->nlat == b->nlat &&
           a->nlon == b->nlon && a->lat0_deg == b->lat0_deg && a->dlat_deg == b->dlat_deg &&
           a->lon0_deg == b->lon0_deg && a->dlon_deg == b->dlon_deg &&
           a->time_s[a->nt - 1] < b->time_s[0];
}

/* One member's fields of a role in files of one step each (ECMWF's and
 * NCEP's file per step) stacked in time in one pass: each step copied
 * once (the pairwise joining of zm_forecast_from_fields would copy the
 * growing field once per file, quadratic in the steps). Runs of fields on
 * one grid, of one variable, whose steps follow each other; others are left
 * to zm_forecast_from_fields. */
static int stack_steps(zm_field *f, int *n, zm_error *err)
{
    qsort(f, (size_t)*n, sizeof *f, by_first_time);
    int m = 0;
    for (int a = 0; a < *n;) {
        int b = a + 1, nt = f[a].nt;
        while (b < *n && stackable(&f[b - 1], &f[b]))
            nt += f[b++].nt;
        if (b - a > 1) {
            size_t plane = (size_t)f[a].nlat * (size_t)f[a].nlon, nv = 0;
            int ragged = 0;
            for (int i = a; i < b; i++) {
                nv += f[i].rows ? f[i].nvalues : (size_t)f[i].nt * plane;
                ragged |= f[i].rows != NULL;
            }
            double *t = malloc((size_t)nt * sizeof *t);
            float *d = zm_field_data_alloc((nv ? nv : 1) * sizeof *d);
            zm_field_row *rows =
                ragged ? malloc((size_t)nt * (size_t)f[a].nlat * sizeof *rows) : NULL;
            if (!t || !d || (ragged && !rows)) {
                free(t);
                free(d);
                free(rows);
                return zm_error_set(err, ZM_ENOMEM, "ensemble: out of memory stacking %s",
                                    f[a].variable);
            }
            double nmiss = 0;
            size_t off = 0;
            int s = 0;
            for (int i = a; i < b; i++) {
                size_t nn = f[i].rows ? f[i].nvalues : (size_t)f[i].nt * plane;
                memcpy(t + s, f[i].time_s, (size_t)f[i].nt * sizeof *t);
                memcpy(d + off, f[i].data, nn * sizeof *d);
                for (int k = 0; ragged && k < f[i].nt; k++)
                    for (int j = 0; j < f[i].nlat; j++) {
                        size_t q = (size_t)(s + k) * (size_t)f[a].nlat + (size_t)j;
                        if (f[i].rows) {
                            rows[q] = f[i].rows[(size_t)k * (size_t)f[i].nlat + (size_t)j];
                            rows[q].off += off;
                        } else {
                            rows[q].off = off + ((size_t)k * (size_t)f[i].nlat + (size_t)j) *
                                                    (size_t)f[i].nlon;
                            rows[q].i0 = 0;
                            rows[q].n = f[i].nlon;
                        }
                    }
                nmiss += f[i].missing_share * (double)nn;
                off += nn;
                s += f[i].nt;
                if (i > a)
                    zm_field_free(&f[i]);
            }
            free(f[a].time_s);
            free(f[a].data);
            free(f[a].rows);
            f[a].time_s = t;
            f[a].data = d;
            f[a].rows = rows;
            f[a].nvalues = ragged ? off : 0;
            f[a].nt = nt;
            f[a].missing_share = off ? nmiss / (double)off : 0;
            size_t len = strlen(f[a].file);
            if (!strstr(f[a].file, " and more files"))
                snprintf(f[a].file + len, sizeof f[a].file - len, " and more files");
        }
        f[m++] = f[a];
        a = b;
    }
    *n = m;
    return ZM_OK;
}

/* Moves the fields of one member (in_ensemble 1, its number) or the
 * deterministic ones (in_ensemble 0) into a new array (the originals'
 * arrays set to NULL) and merges them into a forecast. */
/* The fields of one forecast (the ensemble's member `number`, or with
 * in_ensemble 0 the deterministic ones) moved out of all into *mine (n of
 * them). ZM_OK or ZM_ENOMEM. */
static int take_fields(zm_field *all, int nall, int in_ensemble, int number, zm_field **mine,
                       int *n, zm_error *err)
{
    *mine = malloc((size_t)(nall ? nall : 1) * sizeof **mine);
    *n = 0;
    if (!*mine)
        return zm_error_set(err, ZM_ENOMEM, "ensemble: out of memory");
    for (int i = 0; i < nall; i++)
        if (all[i].data && all[i].in_ensemble == in_ensemble &&
            (!in_ensemble || all[i].member == number)) {
            (*mine)[(*n)++] = all[i];
            memset(&all[i], 0, sizeof all[i]); /* moved: every owned array with it */
        }
    return ZM_OK;
}

/* One forecast from the fields taken for it (take_fields; they pass to it,
 * or are freed). */
static int build_taken(zm_field *mine, int n, const zm_forecast_options *opt, const char *what,
                       zm_forecast **out, zm_warnings *warn, zm_error *err)
{
    int rc = stack_steps(mine, &n, err);
    if (rc != ZM_OK) {
        for (int i = 0; i < n; i++)
            zm_field_free(&mine[i]);
        free(mine);
        return rc;
    }
    return zm_forecast_from_fields(mine, n, opt, what, out, warn, err);
}

static int build(zm_field *all, int nall, int in_ensemble, int number,
                 const zm_forecast_options *opt, const char *what, zm_forecast **out,
                 zm_warnings *warn, zm_error *err)
{
    zm_field *mine;
    int n;
    int rc = take_fields(all, nall, in_ensemble, number, &mine, &n, err);
    return rc ? rc : build_taken(mine, n, opt, what, out, warn, err);
}

static int member_files(zm_ensemble *e, member *m, const zm_field *all, const int *fidx, int nall)
{
    m->files = calloc((size_t)e->npaths, sizeof *m->files);
    if (!m->files)
        return ZM_ENOMEM;
    for (int p = 0; p < e->npaths; p++) {
        int used = 0;
        for (int i = 0; i < nall && !used; i++)
            used = fidx[i] == p && all[i].in_ensemble && all[i].member == m->number;
        if (used)
            m->files[m->nfiles++] = e->paths[p];
    }
    return ZM_OK;
}

/* The deterministic fields of a role the members give are dropped. */
static void drop_shadowed(zm_field *all, int nall, zm_warnings *warn)
{
    for (int i = 0; i < nall; i++) {
        if (all[i].in_ensemble || !all[i].data)
            continue;
        for (int j = 0; j < nall; j++)
            if (all[j].in_ensemble && all[j].role == all[i].role) {
                zm_warn(warn, "%s is in the ensemble and in %s ('%s'): using the ensemble's",
                        zm_field_role_name(all[i].role), all[i].file, all[i].variable);
                zm_field_free(&all[i]);
                break;
            }
    }
}

static int copy_paths(zm_ensemble *e, const char *const *paths, int npaths)
{
    e->paths = calloc((size_t)npaths, sizeof *e->paths);
    if (!e->paths)
        return ZM_ENOMEM;
    e->npaths = npaths;
    for (int p = 0; p < npaths; p++)
        if (!(e->paths[p] = strdup(paths[p])))
            return ZM_ENOMEM;
    return ZM_OK;
}

/* The members (numbers nums[0..k-1]) checked against each other and built,
 * then the shared forecast; consumes the fields' arrays. */
/* One member's forecast in the parallel loop of distribute: its fields,
 * its own warnings and error (merged in member order afterwards, so that
 * the result does not depend on the threads). */
typedef struct member_job {
    zm_field *mine;
    int n;
    char what[320];
    zm_warnings warn;
    zm_error err;
    int rc;
} member_job;

static int distribute(zm_ensemble *e, zm_field *all, const int *fidx, int nall, const int *nums,
                      int k, const zm_forecast_options *mopt, int flags, zm_warnings *warn,
                      zm_error *err)
{
    int rc = ZM_OK;
    for (int r = 0; r < ZM_ROLE_COUNT && rc == ZM_OK; r++)
        rc = check_role(all, nall, r, nums, k, flags, warn, err);
    drop_shadowed(all, nall, warn);
    /* The members' forecasts, built two or more at once (each from its own
     * fields: the stacking and packing of some hundred MB of values): the
     * fields taken and the files named in member order first. */
    member_job *job = rc == ZM_OK && k > 0 ? calloc((size_t)k, sizeof *job) : NULL;
    if (rc == ZM_OK && k > 0 && !job)
        return zm_error_set(err, ZM_ENOMEM, "ensemble: out of memory");
    int base = e->n, ntaken = 0;
    for (int q = 0; q < k && rc == ZM_OK; q++, ntaken++) {
        member *m = &e->m[base + q];
        m->number = nums[q];
        if (member_files(e, m, all, fidx, nall) != ZM_OK)
            rc = zm_error_set(err, ZM_ENOMEM, "ensemble: out of memory");
        else
            rc = take_fields(all, nall, 1, m->number, &job[q].mine, &job[q].n, err);
        snprintf(job[q].what, sizeof job[q].what, "ensemble member %d (%s%s)", m->number,
                 m->nfiles ? m->files[0] : "", m->nfiles > 1 ? " and more files" : "");
    }
    if (rc == ZM_OK) {
#pragma omp parallel for schedule(dynamic, 1)
        for (int q = 0; q < k; q++)
            job[q].rc = build_taken(job[q].mine, job[q].n, mopt, job[q].what, &e->m[base + q].fc,
                                    &job[q].warn, &job[q].err);
        /* in member order: the warnings, and the first member's error (the
         * members after it are dropped, as when built one by one) */
        for (int q = 0; q < k; q++) {
            if (rc != ZM_OK) {
                zm_forecast_destroy(e->m[base + q].fc);
                e->m[base + q].fc = NULL;
                continue;
            }
            for (int w = 0; w < job[q].warn.count; w++)
                zm_warn(warn, "%s", job[q].warn.text[w]);
            if (warn)
                warn->dropped += job[q].warn.dropped;
            if ((rc = job[q].rc) != ZM_OK) {
                if (err)
                    *err = job[q].err;
            } else
                e->n++;
        }
    } else {
        for (int q = 0; q < ntaken; q++) {
            for (int i = 0; i < job[q].n; i++)
                zm_field_free(&job[q].mine[i]);
            free(job[q].mine);
        }
    }
    free(job);
    int nshared = 0;
    for (int i = 0; i < nall; i++)
        nshared += !all[i].in_ensemble && all[i].data != NULL;
    if (rc == ZM_OK && nshared)
        rc = build(all, nall, 0, 0, mopt, "the deterministic files", &e->shared, warn, err);
    return rc;
}

int zm_ensemble_open(const char *const *paths, int npaths, const zm_forecast_options *opt,
                     int flags, zm_ensemble **out, zm_warnings *warn, zm_error *err)
{
    if (!out)
        return zm_error_set(err, ZM_EINVAL, "ensemble: no place for the result");
    *out = NULL;
    if (!paths || npaths < 1)
        return zm_error_set(err, ZM_EINVAL, "ensemble: no files given");
    zm_forecast_options o = {0};
    if (opt)
        o = *opt;
    o.members = ZM_MEMBERS_ALL;
    zm_field *all = NULL;
    int *fidx = NULL, nall = 0, nums[ZM_MAX_MEMBERS], k = 0;
    int rc = zm_read_files(paths, npaths, &o, &all, &fidx, &nall, warn, err);
    if (rc == ZM_OK && (k = zm_member_numbers(all, nall, nums)) < 0)
        rc = zm_error_set(err, ZM_ERANGE, "ensemble: more than %d members", ZM_MAX_MEMBERS);
    if (rc == ZM_OK && k == 0)
        rc = zm_error_set(err, ZM_EPARSE,
                          "no ensemble members in %s%s (no GRIB perturbationNumber, no NetCDF "
                          "number/realization/member dimension)",
                          paths[0], npaths > 1 ? " and the other files" : "");
    zm_ensemble *e = rc == ZM_OK ? calloc(1, sizeof *e) : NULL;
    if (rc == ZM_OK &&
        (!e || !(e->m = calloc((size_t)k, sizeof *e->m)) || copy_paths(e, paths, npaths) != ZM_OK))
        rc = zm_error_set(err, ZM_ENOMEM, "ensemble: out of memory");
    if (rc == ZM_OK)
        e->cap = k;
    for (int i = 0; rc == ZM_OK && i < nall; i++)
        if (all[i].in_ensemble && all[i].ensemble_size > e->stated)
            e->stated = all[i].ensemble_size;
    /* overrides were applied by the readers; that each named variable is
     * somewhere is checked over the members and the shared files below */
    zm_forecast_options mopt = o;
    mopt.overrides = NULL;
    mopt.noverrides = 0;
    if (rc == ZM_OK)
        rc = distribute(e, all, fidx, nall, nums, k, &mopt, flags, warn, err);
    for (int q = 0; rc == ZM_OK && q < o.noverrides; q++) {
        zm_field_role r = o.overrides[q].role;
        if (!zm_forecast_field(e->m[0].fc, r) && !(e->shared && zm_forecast_field(e->shared, r)))
            rc = zm_error_set(err, ZM_EPARSE, "variable '%s' named for %s is in none of the files",
                              o.overrides[q].name, zm_field_role_name(r));
    }
    for (int i = 0; i < nall; i++)
        zm_field_free(&all[i]);
    free(all);
    free(fidx);
    if (rc != ZM_OK) {
        zm_ensemble_destroy(e);
        return rc;
    }
    *out = e;
    return ZM_OK;
}

void zm_ensemble_destroy(zm_ensemble *e)
{
    if (!e)
        return;
    for (int k = 0; k < e->cap && e->m; k++) {
        zm_forecast_destroy(e->m[k].fc);
        free(e->m[k].files);
    }
    free(e->m);
    zm_forecast_destroy(e->shared);
    for (int p = 0; p < e->npaths && e->paths; p++)
        free(e->paths[p]);
    free(e->paths);
    free(e);
}

int zm_ensemble_count(const zm_ensemble *e)
{
    return e ? e->n : 0;
}

void zm_ensemble_members_text(const zm_ensemble *e, char *buf, size_t len)
{
    int nums[ZM_MAX_MEMBERS], n = 0;
    for (int k = 0; e && k < e->n; k++)
        nums[n++] = e->m[k].number;
    zm_members_text(nums, n, buf, len);
}

int zm_ensemble_number(const zm_ensemble *e, int k)
{
    return e && k >= 0 && k < e->n ? e->m[k].number : -1;
}

const char *zm_ensemble_kind(int number)
{
    return number == 0 ? "control" : "perturbed";
}

int zm_ensemble_find(const zm_ensemble *e, int number)
{
    for (int k = 0; e && k < e->n; k++)
        if (e->m[k].number == number)
            return k;
    return -1;
}

int zm_ensemble_stated_size(const zm_ensemble *e)
{
    return e ? e->stated : 0;
}

const zm_forecast *zm_ensemble_member(const zm_ensemble *e, int k)
{
    return e && k >= 0 && k < e->n ? e->m[k].fc : NULL;
}

const zm_forecast *zm_ensemble_shared(const zm_ensemble *e)
{
    return e ? e->shared : NULL;
}

const char *const *zm_ensemble_files(const zm_ensemble *e, int k, int *n)
{
    if (n)
        *n = 0;
    if (!e || k < 0 || k >= e->n)
        return NULL;
    if (n)
        *n = e->m[k].nfiles;
    return (const char *const *)e->m[k].files;
}

void zm_ensemble_sample(const zm_ensemble *e, int k, double time_s, double lat_deg, double lon_deg,
                        zm_sample *out)
{
    memset(out, 0, sizeof *out);
    if (!e || k < 0 || k >= e->n) {
        out->waves = out->wind = out->current = ZM_SAMPLE_ABSENT;
        return;
    }
    zm_forecast_sample(e->m[k].fc, time_s, lat_deg, lon_deg, out);
    if (!e->shared || (out->waves != ZM_SAMPLE_ABSENT && out->wind != ZM_SAMPLE_ABSENT &&
                       out->current != ZM_SAMPLE_ABSENT))
        return;
    zm_sample s;
    zm_forecast_sample(e->shared, time_s, lat_deg, lon_deg, &s);
    if (out->waves == ZM_SAMPLE_ABSENT) {
        out->waves = s.waves;
        out->sea.hs_m = s.sea.hs_m;
        out->sea.t1_s = s.sea.t1_s;
        out->sea.wave_from_rad = s.sea.wave_from_rad;
    }
    if (out->wind == ZM_SAMPLE_ABSENT) {
        out->wind = s.wind;
        out->sea.wind_speed_mps = s.sea.wind_speed_mps;
        out->sea.wind_from_rad = s.sea.wind_from_rad;
    }
    if (out->current == ZM_SAMPLE_ABSENT) {
        out->current = s.current;
        out->sea.current_east_mps = s.sea.current_east_mps;
        out->sea.current_north_mps = s.sea.current_north_mps;
    }
}
