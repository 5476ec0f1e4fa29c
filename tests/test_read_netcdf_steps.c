/* Tests of the steps of the netCDF reader's read_field (src/weather/
 * read_netcdf.c) that the layout tests of test_read_netcdf.c do not reach:
 * each refusal of the dimension, axis and time steps names file, variable
 * and what is wrong, and the value map (valid range in packed and in
 * unpacked units, a wave "to" direction) gives the values worked out by
 * hand below. Each case is a small CDL text turned into netCDF by ncgen.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../src/weather/weather_internal.h"

#define PI 3.14159265358979323846

typedef struct case_nc {
    char dir[64];
    char path[128];
} case_nc;

/* The CDL text (netcdf NAME { ... }) into DIR/NAME.nc by ncgen (classic). */
static void make_case(case_nc *t, const char *name, const char *cdl)
{
    snprintf(t->dir, sizeof t->dir, "/tmp/zm_ncsteps_XXXXXX");
    cr_assert(mkdtemp(t->dir) != NULL, "mkdtemp failed");
    char cdlpath[160];
    snprintf(cdlpath, sizeof cdlpath, "%s/%s.cdl", t->dir, name);
    snprintf(t->path, sizeof t->path, "%s/%s.nc", t->dir, name);
    FILE *f = fopen(cdlpath, "w");
    cr_assert(f != NULL);
    fprintf(f, "netcdf %s {\n%s\n}\n", name, cdl);
    fclose(f);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "ncgen -k classic -o '%s' '%s'", t->path, cdlpath);
    cr_assert(system(cmd) == 0, "ncgen failed: %s", cmd);
    unlink(cdlpath);
}

static void drop_case(case_nc *t)
{
    unlink(t->path);
    rmdir(t->dir);
}

static void free_fields(zm_field *f, int n)
{
    for (int k = 0; k < n; k++)
        zm_field_free(&f[k]);
    free(f);
}

/* zm_read_netcdf of path over region rg (NULL: all of it). */
static int read_case(const char *path, const zm_region *rg, zm_field **f, int *n, zm_error *e)
{
    zm_forecast_options o;
    memset(&o, 0, sizeof o);
    if (rg)
        o.region = *rg;
    static zm_warnings w;
    zm_warnings_clear(&w);
    zm_error_clear(e);
    return zm_read_netcdf(path, &o, f, n, &w, e);
}

/* Reads the case (region rg, or all of it) and expects code with a message
 * naming the file, n1 and n2. */
static void expect_refused(const char *name, const char *cdl, const zm_region *rg, int code,
                           const char *n1, const char *n2)
{
    case_nc t;
    make_case(&t, name, cdl);
    zm_field *f = NULL;
    int n = 0;
    zm_error e;
    int rc = read_case(t.path, rg, &f, &n, &e);
    cr_assert_eq(rc, code, "%s: rc %d (%s)", name, rc, e.msg);
    cr_assert_null(f);
    cr_assert(strstr(e.msg, name), "%s: message must name the file: %s", name, e.msg);
    cr_assert(strstr(e.msg, n1), "%s: message must say '%s': %s", name, n1, e.msg);
    cr_assert(!n2 || strstr(e.msg, n2), "%s: message must say '%s': %s", name, n2, e.msg);
    drop_case(&t);
}

/* A 3 x 4 grid at 1 deg, two steps 3 h apart, Hs in m. */
#define AXES                                                                                       \
    "dimensions: time = 2 ; latitude = 3 ; longitude = 4 ;\n"                                      \
    "variables:\n"                                                                                 \
    " double time(time) ; time:units = \"hours since 2024-01-01 00:00:00\" ;\n"                    \
    " double latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"                          \
    " double longitude(longitude) ; longitude:units = \"degrees_east\" ;\n"
#define HS_DECL " float VHM0(time, latitude, longitude) ; VHM0:units = \"m\" ;\n"
#define HS_DATA " VHM0 = 1,2,3,4, 5,6,7,8, 9,10,11,12, 1,2,3,4, 5,6,7,8, 9,10,11,12 ;\n"

Test(ncread_steps, region_latitudes_outside_the_grid)
{
    zm_region rg = {10.0, 20.0, 0.0, 3.0, 0.0, 0.0};
    expect_refused("steps_lat_outside",
                   AXES HS_DECL "data:\n time = 0, 3 ; latitude = 50, 51, 52 ;\n"
                                " longitude = 0, 1, 2, 3 ;\n" HS_DATA,
                   &rg, ZM_ERANGE, "region latitudes 10..20", "50..52");
}

Test(ncread_steps, no_time_dimension)
{
    expect_refused("steps_no_time",
                   "dimensions: latitude = 3 ; longitude = 4 ;\nvariables:\n"
                   " double latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"
                   " double longitude(longitude) ; longitude:units = \"degrees_east\" ;\n"
                   " float VHM0(latitude, longitude) ; VHM0:units = \"m\" ;\n"
                   "data:\n latitude = 50, 51, 52 ; longitude = 0, 1, 2, 3 ;\n"
                   " VHM0 = 1,2,3,4, 5,6,7,8, 9,10,11,12 ;\n",
                   NULL, ZM_EPARSE, "'VHM0' has no time dimension", NULL);
}

Test(ncread_steps, time_dimension_without_coordinate)
{
    expect_refused("steps_time_nocoord",
                   "dimensions: time = 2 ; latitude = 3 ; longitude = 4 ;\nvariables:\n"
                   " double latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"
                   " double longitude(longitude) ; longitude:units = \"degrees_east\" ;\n" HS_DECL
                   "data:\n latitude = 50, 51, 52 ; longitude = 0, 1, 2, 3 ;\n" HS_DATA,
                   NULL, ZM_EPARSE, "time dimension 'time' has no coordinate variable", NULL);
}

Test(ncread_steps, no_latitude_longitude_coordinates)
{
    expect_refused("steps_no_latlon",
                   "dimensions: time = 2 ; y = 3 ; x = 4 ;\nvariables:\n"
                   " double time(time) ; time:units = \"hours since 2024-01-01 00:00:00\" ;\n"
                   " float VHM0(time, y, x) ; VHM0:units = \"m\" ;\n"
                   "data:\n time = 0, 3 ;\n" HS_DATA,
                   NULL, ZM_EPARSE, "no 1-D latitude and longitude coordinate", NULL);
}

Test(ncread_steps, two_dimensions_for_one_axis)
{
    expect_refused("steps_two_lat",
                   "dimensions: time = 2 ; lat = 1 ; latitude = 3 ; longitude = 4 ;\n"
                   "variables:\n"
                   " double time(time) ; time:units = \"hours since 2024-01-01 00:00:00\" ;\n"
                   " double lat(lat) ; lat:units = \"degrees_north\" ;\n"
                   " double latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"
                   " double longitude(longitude) ; longitude:units = \"degrees_east\" ;\n"
                   " float VHM0(time, lat, latitude, longitude) ; VHM0:units = \"m\" ;\n"
                   "data:\n time = 0, 3 ; lat = 50 ; latitude = 50, 51, 52 ;\n"
                   " longitude = 0, 1, 2, 3 ;\n" HS_DATA,
                   NULL, ZM_EPARSE, "'lat' and 'latitude' are both taken for the same axis", NULL);
}

Test(ncread_steps, longitude_decreasing_or_single)
{
    expect_refused("steps_lon_down",
                   AXES HS_DECL "data:\n time = 0, 3 ; latitude = 50, 51, 52 ;\n"
                                " longitude = 3, 2, 1, 0 ;\n" HS_DATA,
                   NULL, ZM_EPARSE, "longitude coordinate 'longitude' decreases", NULL);
    expect_refused("steps_lon_one",
                   "dimensions: time = 2 ; latitude = 3 ; longitude = 1 ;\nvariables:\n"
                   " double time(time) ; time:units = \"hours since 2024-01-01 00:00:00\" ;\n"
                   " double latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"
                   " double longitude(longitude) ; longitude:units = \"degrees_east\" ;\n" HS_DECL
                   "data:\n time = 0, 3 ; latitude = 50, 51, 52 ; longitude = 0 ;\n"
                   " VHM0 = 1,2,3, 4,5,6 ;\n",
                   NULL, ZM_EPARSE, "single value; a grid needs two", NULL);
}

Test(ncread_steps, text_variable)
{
    expect_refused("steps_text",
                   AXES " char VHM0(time, latitude, longitude) ;\n"
                        "data:\n time = 0, 3 ; latitude = 50, 51, 52 ;\n"
                        " longitude = 0, 1, 2, 3 ;\n",
                   NULL, ZM_EPARSE, "'VHM0' holds text, not numbers", NULL);
}

/* The value map, worked out by hand. Hs packed as short, scale 0.01:
 * valid_range in the packed type (short 0..1500) compares raw values, so
 * raw 1600 (16 m) is missing and raw 1500 is 15 m; a wave "to" direction
 * of 10 degrees is "from" 190 degrees = 3.3161 rad, 350 "to" is 170
 * "from"; a valid_max of 355 degrees given in the unpacked (float) type of
 * a packed direction (scale 0.1) becomes raw 3550, so raw 3580 (358 deg) is
 * missing. */
Test(ncread_steps, valid_range_and_to_direction)
{
    case_nc t;
    make_case(&t, "steps_values",
              "dimensions: time = 2 ; latitude = 2 ; longitude = 2 ;\nvariables:\n"
              " double time(time) ; time:units = \"hours since 2024-01-01 00:00:00\" ;\n"
              " double latitude(latitude) ; latitude:units = \"degrees_north\" ;\n"
              " double longitude(longitude) ; longitude:units = \"degrees_east\" ;\n"
              " short VHM0(time, latitude, longitude) ; VHM0:units = \"m\" ;\n"
              "  VHM0:scale_factor = 0.01 ; VHM0:add_offset = 0. ;\n"
              "  VHM0:valid_range = 0s, 1500s ;\n"
              " short VMDR(time, latitude, longitude) ; VMDR:units = \"degree\" ;\n"
              "  VMDR:standard_name = \"sea_surface_wave_to_direction\" ;\n"
              "  VMDR:scale_factor = 0.1f ; VMDR:add_offset = 0.f ;\n"
              "  VMDR:valid_max = 355.f ;\n"
              "data:\n time = 0, 3 ; latitude = 50, 51 ; longitude = 0, 1 ;\n"
              " VHM0 = 100, 1500, 1600, 250, 100, 100, 100, 100 ;\n"
              " VMDR = 100, 3500, 3580, 900, 0, 0, 0, 0 ;\n");
    zm_field *f = NULL;
    int n = 0;
    zm_error e;
    cr_assert_eq(read_case(t.path, NULL, &f, &n, &e), ZM_OK, "%s", e.msg);
    const zm_field *hs = NULL, *dir = NULL;
    for (int k = 0; k < n; k++) {
        if (f[k].role == ZM_ROLE_HS)
            hs = &f[k];
        if (f[k].role == ZM_ROLE_WAVE_FROM)
            dir = &f[k];
    }
    cr_assert(hs && dir);
    cr_assert_float_eq(hs->data[0], 1.0, 1e-6);
    cr_assert_float_eq(hs->data[1], 15.0, 1e-5);
    cr_assert(isnan(hs->data[2]), "raw 1600 is outside valid_range: %g", (double)hs->data[2]);
    cr_assert_float_eq(hs->data[3], 2.5, 1e-6);
    cr_assert_float_eq(dir->data[0], 190.0 * PI / 180.0, 1e-6);
    cr_assert_float_eq(dir->data[1], 170.0 * PI / 180.0, 1e-6);
    cr_assert(isnan(dir->data[2]), "358 deg is above valid_max 355: %g", (double)dir->data[2]);
    cr_assert_float_eq(dir->data[3], 270.0 * PI / 180.0, 1e-6);
    cr_assert(strstr(dir->conversion, "'to' direction -> 'from'"), "%s", dir->conversion);
    free_fields(f, n);
    drop_case(&t);
}
