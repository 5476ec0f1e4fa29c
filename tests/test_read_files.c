/* Reading a set of files on one or on two guarded reader children at once
 * (zm_read_files, zm_guard_set_children): the same fields in the same
 * order, bit for bit, the same warnings in the same order, and on a
 * damaged file the same error, that of the first failing file in argument
 * order. Small generated ECMWF ENS-layout files (tests/support/ens_files.h)
 * on two grids, read over a voyage's corridor (so that the rows of the
 * corridor, computed once per grid and corridor, are shared between files
 * and recomputed when the grid changes).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../src/weather/file_guard.h"
#include "../src/weather/weather_internal.h"
#include "helpers.h"
#include "support/ens_files.h"

/* 2026-01-10T00:00Z (date -u -d 2026-01-10T00:00Z +%s) */
#define BASE_S 1768003200.0
#define NFILES 6

/* two MARS area subsets at 1 deg: fields of alternating files lie on
 * different grids */
static const zt_ens_grid GRID_A = {56.0, -80.0, 1.0, 21, 85};
static const zt_ens_grid GRID_B = {58.0, -78.0, 1.0, 23, 80};

static char dir[64];

static void setup(void)
{
    temp_dir_make(dir, sizeof dir, "rdf");
}

static void teardown(void)
{
    zm_guard_set_children(0);
    temp_dir_remove(dir);
}

/* NFILES files: steps 0, 3, 6 h, winds (enfo) and waves (waef), grids A
 * and B alternating, 3 members each. */
static void write_files(char files[][256], const char **list)
{
    static const int numbers[3] = {0, 1, 2};
    for (int k = 0; k < NFILES; k++) {
        int waves = k % 2;
        zt_ens_ecmwf_name(files[k], 256, dir, BASE_S, 3L * (k / 2), waves ? "waef" : "enfo");
        zt_ens_step s = {(k / 2) % 2 ? &GRID_B : &GRID_A,
                         numbers,
                         3,
                         51,
                         98,
                         !waves,
                         waves,
                         BASE_S,
                         3L * (k / 2),
                         16,
                         0};
        cr_assert_eq(zt_ens_write_grib_step(files[k], &s), 0, "%s: %s", files[k], zt_ens_error);
        list[k] = files[k];
    }
}

/* The options route reads with: a box and a corridor with its cone. */
static void voyage_options(zm_forecast_options *o, zm_corridor *c)
{
    memset(o, 0, sizeof *o);
    memset(c, 0, sizeof *c);
    o->region.lat_min_deg = 38;
    o->region.lat_max_deg = 56;
    o->region.lon_min_deg = -76;
    o->region.lon_max_deg = 2;
    o->members = ZM_MEMBERS_ALL;
    c->npoints = 2;
    c->lat_deg[0] = 50.8, c->lon_deg[0] = -1.3;
    c->lat_deg[1] = 40.5, c->lon_deg[1] = -73.9;
    c->half_width_m = 300e3;
    c->t_depart_s = BASE_S;
    c->max_sog_mps = 5; /* a cone that cuts the later steps' rows */
    c->start_radius_m = 50e3;
    o->corridor = c;
}

typedef struct reading {
    int rc, n;
    zm_field *f;
    int *fidx;
    zm_warnings w;
    zm_error e;
} reading;

static void read_with(int children, const char **list, int n, const zm_forecast_options *o,
                      reading *r)
{
    memset(r, 0, sizeof *r);
    zm_guard_set_children(children);
    r->rc = zm_read_files(list, n, o, &r->f, &r->fidx, &r->n, &r->w, &r->e);
    zm_guard_set_children(0);
}

static void free_reading(reading *r)
{
    for (int k = 0; k < r->n; k++)
        zm_field_free(&r->f[k]);
    free(r->f);
    free(r->fidx);
}

static size_t held(const zm_field *f)
{
    return f->rows ? f->nvalues : (size_t)f->nt * (size_t)f->nlat * (size_t)f->nlon;
}

/* a and b hold the same fields, bit for bit, and the same warnings. */
static void same_reading(const reading *a, const reading *b)
{
    cr_assert_eq(a->rc, b->rc);
    cr_assert_eq(a->n, b->n);
    for (int k = 0; k < a->n; k++) {
        const zm_field *x = &a->f[k], *y = &b->f[k];
        cr_assert_eq(a->fidx[k], b->fidx[k], "field %d", k);
        cr_assert_eq(x->role, y->role, "field %d", k);
        cr_assert_eq(x->member, y->member, "field %d", k);
        cr_assert_str_eq(x->file, y->file);
        cr_assert_str_eq(x->variable, y->variable);
        cr_assert(x->nt == y->nt && x->nlat == y->nlat && x->nlon == y->nlon, "field %d", k);
        cr_assert(x->lat0_deg == y->lat0_deg && x->lon0_deg == y->lon0_deg, "field %d", k);
        cr_assert_eq(memcmp(x->time_s, y->time_s, (size_t)x->nt * sizeof *x->time_s), 0);
        cr_assert_eq(x->rows != NULL, y->rows != NULL, "field %d", k);
        if (x->rows)
            cr_assert_eq(
                memcmp(x->rows, y->rows, (size_t)x->nt * (size_t)x->nlat * sizeof *x->rows), 0,
                "field %d: rows differ", k);
        cr_assert_eq(held(x), held(y), "field %d", k);
        cr_assert_eq(memcmp(x->data, y->data, held(x) * sizeof *x->data), 0,
                     "field %d: values differ", k);
    }
    cr_assert_eq(a->w.count, b->w.count);
    cr_assert_eq(a->w.dropped, b->w.dropped);
    for (int k = 0; k < a->w.count; k++)
        cr_assert_str_eq(a->w.text[k], b->w.text[k], "warning %d", k);
}

Test(read_files, one_or_two_children_read_the_same, .init = setup, .fini = teardown, .timeout = 60)
{
    char files[NFILES][256];
    const char *list[NFILES];
    write_files(files, list);
    zm_forecast_options o;
    zm_corridor c;
    voyage_options(&o, &c);
    cr_assert_eq(zm_guard_children(NFILES) >= 1, 1);
    zm_guard_set_children(2);
    int two = zm_guard_children(NFILES);
    zm_guard_set_children(0);
    cr_assert_eq(two, 2, "two children asked for: %d", two);
    reading one, both;
    /* every member (as zm_ensemble_open reads) */
    read_with(1, list, NFILES, &o, &one);
    read_with(2, list, NFILES, &o, &both);
    cr_assert_eq(one.rc, ZM_OK, "%s", one.e.msg);
    /* 3 members x (2 wind roles in enfo, 3 wave roles in waef) per step */
    cr_assert_eq(one.n, 3 * (2 + 3) * 3, "%d fields", one.n);
    /* the corridor applies: the rows hold less than the box */
    size_t box = (size_t)one.f[0].nt * (size_t)one.f[0].nlat * (size_t)one.f[0].nlon;
    cr_assert(one.f[0].rows && held(&one.f[0]) < box, "%zu of %zu values", held(&one.f[0]), box);
    same_reading(&one, &both);
    free_reading(&one);
    free_reading(&both);
    /* the control only (as zm_forecast_open reads): each file warns that it
     * holds an ensemble, naming itself, so the warnings' order is the
     * files' */
    o.members = ZM_MEMBERS_DEFAULT;
    read_with(1, list, NFILES, &o, &one);
    read_with(2, list, NFILES, &o, &both);
    cr_assert_eq(one.rc, ZM_OK, "%s", one.e.msg);
    cr_assert_eq(one.n, (2 + 3) * 3, "%d fields", one.n);
    cr_assert_eq(one.w.count, NFILES, "%d warnings", one.w.count);
    for (int k = 0; k < NFILES; k++)
        cr_assert(strstr(one.w.text[k], files[k]) != NULL, "warning %d: %s", k, one.w.text[k]);
    same_reading(&one, &both);
    free_reading(&one);
    free_reading(&both);
}

/* A damaged second file (cut inside its first message: the structure
 * check fails) among three: the error is that file's, the same with one or
 * two children, and a third file that is damaged too does not change it. */
Test(read_files, error_in_the_second_file_is_reported_as_before, .init = setup, .fini = teardown,
     .timeout = 60)
{
    char files[NFILES][256];
    const char *list[NFILES];
    write_files(files, list);
    for (int k = 1; k <= 2; k++) {
        FILE *f = fopen(files[k], "r+b");
        cr_assert(f);
        cr_assert_eq(ftruncate(fileno(f), 200 + 100 * k), 0);
        fclose(f);
    }
    zm_forecast_options o;
    zm_corridor c;
    voyage_options(&o, &c);
    reading one, both;
    read_with(1, list, 3, &o, &one);
    read_with(2, list, 3, &o, &both);
    cr_assert_neq(one.rc, ZM_OK);
    cr_assert(strstr(one.e.msg, files[1]) != NULL, "the error names %s: %s", files[1], one.e.msg);
    cr_assert_eq(one.rc, both.rc);
    cr_assert_str_eq(one.e.msg, both.e.msg);
    cr_assert_eq(one.w.count, both.w.count);
    for (int k = 0; k < one.w.count; k++)
        cr_assert_str_eq(one.w.text[k], both.w.text[k]);
    free_reading(&one);
    free_reading(&both);
    /* a missing first file: its error, before any other file's */
    list[0] = "/nonexistent/zermelo-read-files.grib2";
    read_with(2, list, 3, &o, &both);
    cr_assert_eq(both.rc, ZM_EIO, "%s", both.e.msg);
    cr_assert(strstr(both.e.msg, list[0]) != NULL, "%s", both.e.msg);
    free_reading(&both);
}
