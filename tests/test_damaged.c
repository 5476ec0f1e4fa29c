/* Damaged forecast files (README "Damaged files"): values that used to loop
 * forever, structural damage found before the libraries see the bytes, the
 * guarded child that turns a library's crash, hang or exhaustion into
 * ZM_EDAMAGED, and the program's messages and exit codes (3 for damage the
 * checks name, 7 for a reader that crashed or hung). Files are made at test
 * time; the crashers the fuzzers found are in tests/fixtures/damaged/.
 * SPDX-License-Identifier: MIT */
#define _GNU_SOURCE 1 /* process_vm_readv */
#include <criterion/criterion.h>
#include <stdint.h>
#include <dirent.h>
#include <eccodes.h>
#include <math.h>
#include <netcdf.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <errno.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "../src/weather/file_check.h"
#include "../src/weather/file_guard.h"
#include "../src/weather/weather_internal.h"
#include "helpers.h"
#include "zermelo/synth.h"

#define PI 3.14159265358979323846
#define DAMAGED_DIR ZM_SOURCE_DIR "/tests/fixtures/damaged"

static char dir[64];

static void mkdir_tmp(void)
{
    temp_dir_make(dir, sizeof dir, "damaged");
}

static void rm_tmp(void)
{
    if (temp_dir_remove(dir) != 0)
        cr_log_info("could not remove %s", dir);
}

static const char *tmp_path(const char *name)
{
    static char p[8][160];
    static int k;
    char *s = p[k++ % 8];
    snprintf(s, 160, "%s/%s", dir, name);
    return s;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void write_bytes(const char *path, const void *b, size_t n)
{
    FILE *f = fopen(path, "wb");
    cr_assert(f);
    cr_assert_eq(fwrite(b, 1, n, f), n);
    fclose(f);
}

static int open_one(const char *path, zm_forecast **fc, zm_error *e)
{
    const char *p[1] = {path};
    zm_warnings w = {0};
    zm_error_clear(e);
    *fc = NULL;
    return zm_forecast_open(p, 1, NULL, fc, &w, e);
}

/* ---- values that looped: directions and longitudes ------------------- */

/* A classic file: VMDR (degrees "from") on 2 x 3 points at one time. */
static void write_dir_file(const char *path, const float dirs[6], const double lon[3],
                           const double lat[2])
{
    int nc, d[3], v[4];
    cr_assert_eq(nc_create(path, NC_CLOBBER, &nc), NC_NOERR);
    nc_def_dim(nc, "time", 1, &d[0]);
    nc_def_dim(nc, "latitude", 2, &d[1]);
    nc_def_dim(nc, "longitude", 3, &d[2]);
    nc_def_var(nc, "time", NC_DOUBLE, 1, &d[0], &v[0]);
    nc_def_var(nc, "latitude", NC_DOUBLE, 1, &d[1], &v[1]);
    nc_def_var(nc, "longitude", NC_DOUBLE, 1, &d[2], &v[2]);
    nc_def_var(nc, "VMDR", NC_FLOAT, 3, d, &v[3]);
    nc_put_att_text(nc, v[0], "units", 20, "hours since 2024-1-1");
    nc_put_att_text(nc, v[1], "units", 13, "degrees_north");
    nc_put_att_text(nc, v[2], "units", 12, "degrees_east");
    nc_put_att_text(nc, v[3], "units", 6, "degree");
    const char *sn = "sea_surface_wave_from_direction";
    nc_put_att_text(nc, v[3], "standard_name", strlen(sn), sn);
    cr_assert_eq(nc_enddef(nc), NC_NOERR);
    double t = 0;
    nc_put_var_double(nc, v[0], &t);
    nc_put_var_double(nc, v[1], lat);
    nc_put_var_double(nc, v[2], lon);
    nc_put_var_float(nc, v[3], dirs);
    cr_assert_eq(nc_close(nc), NC_NOERR);
}

/* Before: Infinity and 1e20 looped forever in finish_value (repeated
 * subtraction of 2 pi), 1e12 took seconds. Now: constant time, Infinity is
 * missing, the others wrapped into [0, 2 pi). */
Test(damaged, direction_infinite_or_huge_is_wrapped_at_once, .init = mkdir_tmp, .fini = rm_tmp,
     .timeout = 20)
{
    const char *path = tmp_path("dirs.nc");
    float dirs[6] = {INFINITY, 1e20f, -1e20f, 1e12f, 45.0f, -90.0f};
    double lon[3] = {0, 1, 2}, lat[2] = {50, 51};
    write_dir_file(path, dirs, lon, lat);
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    zm_error e = {0};
    double t0 = now_s();
    cr_assert_eq(zm_read_netcdf(path, NULL, &f, &n, &w, &e), ZM_OK, "%s", e.msg);
    cr_assert_lt(now_s() - t0, 2.0, "took %.1f s", now_s() - t0);
    cr_assert_eq(n, 1);
    const float *v = f[0].data;
    cr_assert(isnan(v[0]), "Infinity should be missing, got %g", (double)v[0]);
    for (int i = 1; i < 6; i++)
        cr_assert(v[i] >= 0.0f && v[i] < (float)(2 * PI), "value %d: %g", i, (double)v[i]);
    cr_assert_float_eq(v[4], PI / 4, 1e-6);
    cr_assert_float_eq(v[5], 1.5 * PI, 1e-6);
    zm_field_free(&f[0]);
    free(f);
}

/* Before: a longitude of -1e20 looped forever in the unwrap (adding 360
 * does not change it). Now refused, naming the variable and the index. */
Test(damaged, longitude_absurd_is_refused, .init = mkdir_tmp, .fini = rm_tmp, .timeout = 20)
{
    const char *path = tmp_path("lon.nc");
    float dirs[6] = {10, 20, 30, 40, 50, 60};
    double lon[3] = {0, -1e20, 2}, lat[2] = {50, 51};
    write_dir_file(path, dirs, lon, lat);
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    zm_error e = {0};
    cr_assert_eq(zm_read_netcdf(path, NULL, &f, &n, &w, &e), ZM_EPARSE, "%s", e.msg);
    cr_assert(strstr(e.msg, path) && strstr(e.msg, "longitude") && strstr(e.msg, "index 1") &&
                  strstr(e.msg, "VMDR"),
              "%s", e.msg);
    double lat2[2] = {50, 1e20}, lon2[3] = {0, 1, 2};
    write_dir_file(path, dirs, lon2, lat2);
    cr_assert_eq(zm_read_netcdf(path, NULL, &f, &n, &w, &e), ZM_EPARSE, "%s", e.msg);
    cr_assert(strstr(e.msg, "latitude") && strstr(e.msg, "index 1"), "%s", e.msg);
}

/* Longitudes that go round several times (0, 1, -718+...) unwrap in
 * constant time per value and are then refused as irregular, not looped. */
Test(damaged, longitude_unwrap_many_turns, .init = mkdir_tmp, .fini = rm_tmp, .timeout = 20)
{
    const char *path = tmp_path("lon2.nc");
    float dirs[6] = {10, 20, 30, 40, 50, 60};
    double lon[3] = {700, -700, 2}, lat[2] = {50, 51};
    write_dir_file(path, dirs, lon, lat);
    zm_field *f = NULL;
    int n = 0;
    zm_warnings w = {0};
    zm_error e = {0};
    cr_assert_eq(zm_read_netcdf(path, NULL, &f, &n, &w, &e), ZM_EPARSE, "%s", e.msg);
    cr_assert(strstr(e.msg, "longitude"), "%s", e.msg);
}

/* ---- classic netCDF headers ------------------------------------------ */

/* Before: netCDF-C took 38 s and 7.5 GB on this 16-byte header (2^31 - 1
 * dimensions claimed). Now refused from the header's counts. */
Test(damaged, classic_header_huge_counts, .init = mkdir_tmp, .fini = rm_tmp, .timeout = 20)
{
    static const unsigned char dims[16] = {'C', 'D', 'F', 1, 0, 0, 0, 0,
                                           0, 0, 0, 0x0a, 0x7f, 0xff, 0xff, 0xff};
    const char *path = tmp_path("huge-dims.nc");
    write_bytes(path, dims, sizeof dims);
    zm_forecast *fc;
    zm_error e;
    double t0 = now_s();
    cr_assert_eq(open_one(path, &fc, &e), ZM_EPARSE, "%s", e.msg);
    cr_assert_lt(now_s() - t0, 2.0);
    cr_assert(strstr(e.msg, path) && strstr(e.msg, "damaged") && strstr(e.msg, "dimensions"),
              "%s", e.msg);
    /* the same for variables (CDF-2: 8-byte offsets) and attributes */
    static const unsigned char vars[32] = {'C', 'D', 'F', 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x0b, 0x10, 0, 0, 0};
    cr_assert_eq(zm_check_netcdf_classic_bytes("v.nc", vars, sizeof vars, sizeof vars, &e),
                 ZM_EPARSE);
    cr_assert(strstr(e.msg, "variables"), "%s", e.msg);
    static const unsigned char atts[16] = {'C', 'D', 'F', 1, 0, 0, 0, 0,
                                           0, 0, 0, 0x0c, 0x01, 0, 0, 0};
    /* the dimension list is absent: its tag is wrong */
    cr_assert_eq(zm_check_netcdf_classic_bytes("a.nc", atts, sizeof atts, sizeof atts, &e),
                 ZM_EPARSE);
    cr_assert(strstr(e.msg, "tag"), "%s", e.msg);
}

/* A real classic file passes; its header cut short, or the data it
 * promises cut off, is refused before netCDF-C opens it. */
Test(damaged, classic_header_truncated, .init = mkdir_tmp, .fini = rm_tmp)
{
    const char *path = tmp_path("dirs.nc");
    float dirs[6] = {10, 20, 30, 40, 50, 60};
    double lon[3] = {0, 1, 2}, lat[2] = {50, 51};
    write_dir_file(path, dirs, lon, lat);
    FILE *fp = fopen(path, "rb");
    unsigned char b[4096];
    size_t n = fread(b, 1, sizeof b, fp);
    fclose(fp);
    zm_error e;
    cr_assert_eq(zm_check_netcdf_classic_bytes(path, b, n, n, &e), ZM_OK, "%s", e.msg);
    cr_assert_eq(zm_check_netcdf_classic_bytes(path, b, 60, 60, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "damaged at byte"), "%s", e.msg);
    cr_assert_eq(zm_check_netcdf_classic_bytes(path, b, n - 8, n - 8, &e), ZM_EIO);
    cr_assert(strstr(e.msg, "truncated"), "%s", e.msg);
}

/* ---- GRIB ------------------------------------------------------------ */

/* One message of ecCodes' sample as Hs, its bytes in *out (malloc). */
static size_t grib_message(const char *sample, unsigned char **out)
{
    codes_handle *h = codes_grib_handle_new_from_samples(NULL, sample);
    cr_assert(h, "no ecCodes sample %s", sample);
    size_t n = strlen("swh");
    cr_assert_eq(codes_set_string(h, "shortName", "swh", &n), 0);
    const void *m;
    size_t len;
    cr_assert_eq(codes_get_message(h, &m, &len), 0);
    *out = malloc(len);
    memcpy(*out, m, len);
    codes_handle_delete(h);
    return len;
}

static void expect_grib_refused(const char *name, const unsigned char *b, size_t n, int code,
                                const char *needle)
{
    const char *path = tmp_path(name);
    write_bytes(path, b, n);
    zm_forecast *fc;
    zm_error e;
    cr_assert_eq(open_one(path, &fc, &e), code, "%s: %s", name, e.msg);
    cr_assert(strstr(e.msg, path) && strstr(e.msg, "GRIB message 1") && strstr(e.msg, needle),
              "%s: %s", name, e.msg);
}

Test(damaged, grib2_structure, .init = mkdir_tmp, .fini = rm_tmp)
{
    unsigned char *m;
    size_t len = grib_message("regular_ll_sfc_grib2", &m);
    unsigned char *b = malloc(2 * len);
    zm_error e;
    /* the good message (twice, with a WMO-like heading before) passes */
    memcpy(b, m, len);
    memcpy(b + len, m, len);
    cr_assert_eq(zm_check_grib_bytes("ok", b, 2 * len, &e), ZM_OK, "%s", e.msg);
    const char *good = tmp_path("good.grib2");
    write_bytes(good, m, len);
    zm_forecast *fc;
    cr_assert_eq(open_one(good, &fc, &e), ZM_OK, "%s", e.msg);
    zm_forecast_destroy(fc);
    /* truncated: the file ends inside the message */
    expect_grib_refused("cut.grib2", m, len * 3 / 4, ZM_EIO, "truncated");
    expect_grib_refused("cut16.grib2", m, 12, ZM_EIO, "truncated");
    /* wrong length: shorter than the message (no 7777 there), longer than
     * the file */
    memcpy(b, m, len);
    for (int k = 0; k < 8; k++)
        b[8 + k] = (unsigned char)((uint64_t)(len - 8) >> (56 - 8 * k));
    expect_grib_refused("short-len.grib2", b, len, ZM_EPARSE, "7777");
    memcpy(b, m, len);
    b[12] = 0x7f;
    expect_grib_refused("long-len.grib2", b, len, ZM_EIO, "truncated");
    /* the end marker missing */
    memcpy(b, m, len);
    memcpy(b + len - 4, "0000", 4);
    expect_grib_refused("no-7777.grib2", b, len, ZM_EPARSE, "7777");
    /* a section's length that overruns, and sections out of order */
    memcpy(b, m, len);
    b[16] = 0x7f;
    expect_grib_refused("sec1-len.grib2", b, len, ZM_EPARSE, "section length");
    memcpy(b, m, len);
    b[20] = 4; /* section 1 numbered 4 */
    expect_grib_refused("sec-order.grib2", b, len, ZM_EPARSE, "out of order");
    /* an edition that does not exist */
    memcpy(b, m, len);
    b[7] = 3;
    expect_grib_refused("ed3.grib2", b, len, ZM_EPARSE, "edition 3");
    free(b);
    free(m);
}

Test(damaged, grib1_structure, .init = mkdir_tmp, .fini = rm_tmp)
{
    unsigned char *m;
    size_t len = grib_message("regular_ll_sfc_grib1", &m);
    zm_error e;
    cr_assert_eq(zm_check_grib_bytes("ok", m, len, &e), ZM_OK, "%s", e.msg);
    unsigned char *b = malloc(len);
    expect_grib_refused("cut.grib1", m, len / 2, ZM_EIO, "truncated");
    memcpy(b, m, len);
    memcpy(b + len - 4, "7776", 4);
    expect_grib_refused("no-7777.grib1", b, len, ZM_EPARSE, "7777");
    memcpy(b, m, len);
    b[8] = 0x7f; /* section 1 length */
    expect_grib_refused("sec1.grib1", b, len, ZM_EPARSE, "section 1");
    free(b);
    free(m);
}

/* ---- the guard ----------------------------------------------------------- */

static int child_answers(void *arg, int fd)
{
    (void)arg;
    return write(fd, "answer!!", 8) == 8 ? 0 : 1;
}

static int child_segfaults(void *arg, int fd)
{
    (void)arg, (void)fd;
    raise(SIGSEGV);
    return 0;
}

static int child_aborts(void *arg, int fd)
{
    (void)arg, (void)fd;
    abort();
}

static int child_hangs(void *arg, int fd)
{
    (void)arg, (void)fd;
    while (pause() != 12345) {
    }
    return 0;
}

static int child_fails_check(void *arg, int fd)
{
    (void)arg, (void)fd;
    zm_guard_child_fail("grib_accessor.c:42: x > 0");
    return 1; /* not reached in a guarded child */
}

static __attribute__((unused)) int child_allocates(void *arg, int fd)
{
    size_t mb = *(const size_t *)arg;
    char *p = malloc(mb << 20);
    int got = p != NULL;
    free(p);
    return write(fd, &got, sizeof got) == sizeof got ? 0 : 1;
}

static int child_openmp(void *arg, int fd)
{
    (void)arg;
    int n = 0;
#pragma omp parallel num_threads(2) reduction(+ : n)
    n += 1;
    return write(fd, &n, sizeof n) == sizeof n ? 0 : 1;
}

static int guard_run(int (*fn)(void *, int), void *arg, double timeout_s, double memory_mb,
                     void *buf, size_t n, zm_error *e)
{
    zm_guard g;
    zm_guard_limits lim = {timeout_s, memory_mb};
    zm_error_clear(e);
    int rc = zm_guard_start(&g, "f.grib", &lim, fn, arg, e);
    cr_assert_eq(rc, ZM_OK, "%s", e->msg);
    rc = zm_guard_recv(&g, buf, n, e);
    int rc2 = zm_guard_end(&g, e);
    return rc ? rc : rc2;
}

Test(damaged, guard_answer)
{
    char buf[8];
    zm_error e;
    cr_assert_eq(guard_run(child_answers, NULL, 10, 0, buf, 8, &e), ZM_OK, "%s", e.msg);
    cr_assert_eq(memcmp(buf, "answer!!", 8), 0);
}

Test(damaged, guard_crash)
{
    char buf[8];
    zm_error e;
    cr_assert_eq(guard_run(child_segfaults, NULL, 10, 0, buf, 8, &e), ZM_EDAMAGED);
    /* under AddressSanitizer its handler reports and exits 1 */
    cr_assert(strstr(e.msg, "f.grib is damaged: the reader crashed"), "%s", e.msg);
    cr_assert_eq(guard_run(child_aborts, NULL, 10, 0, buf, 8, &e), ZM_EDAMAGED);
    cr_assert(strstr(e.msg, "crashed"), "%s", e.msg);
}

Test(damaged, guard_hang, .timeout = 20)
{
    char buf[8];
    zm_error e;
    double t0 = now_s();
    cr_assert_eq(guard_run(child_hangs, NULL, 0.5, 0, buf, 8, &e), ZM_EDAMAGED);
    cr_assert_lt(now_s() - t0, 5.0);
    cr_assert(strstr(e.msg, "f.grib is damaged: the reader hung (no answer within 0 s)") ||
                  strstr(e.msg, "f.grib is damaged: the reader hung (no answer within 1 s)"),
              "%s", e.msg);
}

/* ecCodes' assertion handler in the child: the failure is the answer (the
 * head of file_guard.c: magic, rc, nfields, pad, then the zm_error) and the
 * child ends with status 0 instead of aborting. */
Test(damaged, guard_internal_check)
{
    struct {
        uint32_t magic;
        int32_t rc, nfields, pad;
        zm_error err;
    } head;
    zm_error e;
    cr_assert_eq(guard_run(child_fails_check, NULL, 10, 0, &head, sizeof head, &e), ZM_OK, "%s",
                 e.msg);
    cr_assert_eq(head.rc, ZM_EDAMAGED);
    cr_assert(strstr(head.err.msg, "the reader failed an internal check: grib_accessor.c:42"),
              "%s", head.err.msg);
    cr_assert_eq(zm_guard_child_fail("outside a child"), 0);
}

Test(damaged, guard_memory_limit)
{
#if defined(__SANITIZE_ADDRESS__)
    cr_skip_test("RLIMIT_AS is not set under AddressSanitizer (its shadow memory)");
#else
    size_t mb = 512;
    int got = -1;
    zm_error e;
    cr_assert_eq(guard_run(child_allocates, &mb, 10, 64, &got, sizeof got, &e), ZM_OK, "%s",
                 e.msg);
    cr_assert_eq(got, 0, "512 MB allocated under a 64 MB limit");
    mb = 16;
    cr_assert_eq(guard_run(child_allocates, &mb, 10, 64, &got, sizeof got, &e), ZM_OK, "%s",
                 e.msg);
    cr_assert_eq(got, 1, "16 MB refused under a 64 MB limit");
#endif
}

/* libgomp hangs in a child forked by a thread that owns an OpenMP pool;
 * the guard forks from a fresh thread, so OpenMP works in the child. */
Test(damaged, guard_after_openmp, .timeout = 30)
{
    int n = 0;
#pragma omp parallel num_threads(2) reduction(+ : n)
    n += 1;
    cr_assert_eq(n, 2);
    int m = 0;
    zm_error e;
    cr_assert_eq(guard_run(child_openmp, NULL, 20, 0, &m, sizeof m, &e), ZM_OK, "%s", e.msg);
    cr_assert_eq(m, 2);
}

/* The guarded read gives what the reader gives in-process: fields, values
 * bit for bit, warnings and errors; with the values copied out of the
 * child's memory (the default) and through the pipe (the fallback). */
static void guarded_equals_direct(const char *path, int remote)
{
    int nd = 0, ng = 0;
    zm_field *fd = NULL, *fg = NULL;
    zm_warnings wd = {0}, wg = {0};
    zm_error e;
    zm_guard_set_remote_copy(remote);
    cr_assert_eq(zm_read_netcdf(path, NULL, &fd, &nd, &wd, &e), ZM_OK, "%s", e.msg);
    int rg = zm_read_guarded(zm_read_netcdf, 1, path, NULL, &fg, &ng, &wg, &e);
    zm_guard_set_remote_copy(1);
    cr_assert_eq(rg, ZM_OK, "%s", e.msg);
    cr_assert_eq(nd, ng);
    cr_assert_gt(nd, 0);
    for (int k = 0; k < nd; k++) {
        cr_assert_eq(fd[k].role, fg[k].role);
        cr_assert_str_eq(fd[k].variable, fg[k].variable);
        cr_assert_str_eq(fd[k].units, fg[k].units);
        cr_assert_str_eq(fd[k].conversion, fg[k].conversion);
        cr_assert_eq(fd[k].nt, fg[k].nt);
        cr_assert_eq(fd[k].nlat, fg[k].nlat);
        cr_assert_eq(fd[k].nlon, fg[k].nlon);
        cr_assert_eq(memcmp(&fd[k].lat0_deg, &fg[k].lat0_deg, sizeof(double)), 0);
        cr_assert_eq(memcmp(&fd[k].dlon_deg, &fg[k].dlon_deg, sizeof(double)), 0);
        size_t plane = (size_t)fd[k].nt * (size_t)fd[k].nlat * (size_t)fd[k].nlon;
        cr_assert_eq(memcmp(fd[k].time_s, fg[k].time_s, (size_t)fd[k].nt * sizeof(double)), 0);
        cr_assert_eq(memcmp(fd[k].data, fg[k].data, plane * sizeof(float)), 0, "%s: values differ",
                     fd[k].variable);
        zm_field_free(&fd[k]);
        zm_field_free(&fg[k]);
    }
    free(fd);
    free(fg);
    cr_assert_eq(wd.count, wg.count);
    for (int k = 0; k < wd.count; k++)
        cr_assert_str_eq(wd.text[k], wg.text[k]);
}

Test(damaged, guarded_read_equals_direct, .init = mkdir_tmp, .fini = rm_tmp)
{
    char path[160], cmd[512];
    snprintf(path, sizeof path, "%s/era5.nc", dir);
    snprintf(cmd, sizeof cmd, "ncgen -k nc4 -o '%s' '%s/tests/fixtures/cdl/era5_legacy.cdl'",
             path, ZM_SOURCE_DIR);
    cr_assert_eq(system(cmd), 0);
    guarded_equals_direct(path, 1);
    guarded_equals_direct(path, 0);
    /* an error comes back as it is */
    int nd = 0, ng = 0;
    zm_field *fd = NULL, *fg = NULL;
    zm_warnings wd = {0}, wg = {0};
    const char *bad = tmp_path("bad.nc");
    write_bytes(bad, "CDF\001garbage", 11);
    zm_error e1, e2;
    int r1 = zm_read_netcdf(bad, NULL, &fd, &nd, &wd, &e1);
    int r2 = zm_read_guarded(zm_read_netcdf, 1, bad, NULL, &fg, &ng, &wg, &e2);
    cr_assert_eq(r1, r2);
    cr_assert_neq(r1, ZM_OK);
    cr_assert_str_eq(e1.msg, e2.msg);
}

/* A forecast with fields of 8 MB and more (huge pages asked for; the
 * values of the guarded read come out of the child's memory): 0.05 deg
 * over 20 x 20 deg, hourly for 15 h. */
static void write_big_forecast(const char *path)
{
    zm_synth_params p;
    zm_synth_defaults(&p, ZM_SYNTH_UNIFORM_CURRENT);
    p.lat_min_deg = 30, p.lat_max_deg = 50, p.lon_min_deg = -40, p.lon_max_deg = -20;
    p.res_deg = 0.05;
    p.duration_s = 15 * 3600.0, p.step_s = 3600.0;
    p.current_mps = 0.5, p.hs_m = 2.0, p.t1_s = 7.0, p.wind_mps = 8.0;
    p.deflate_level = 1;
    zm_error e;
    cr_assert_eq(zm_synth_write(&p, path, &e), ZM_OK, "%s", e.msg);
}

/* Whether this process may read a child's memory (process_vm_readv; a
 * seccomp filter or Yama's ptrace_scope 2 or 3 refuse it). */
static int can_read_child_memory(void)
{
    int fds[2];
    cr_assert_eq(pipe(fds), 0);
    static int word = 12345;
    pid_t pid = fork();
    if (pid == 0) {
        char c;
        close(fds[1]);
        word = 67890;
        while (read(fds[0], &c, 1) < 0 && errno == EINTR) {
        }
        _exit(0);
    }
    close(fds[0]);
    int got = 0;
    struct timespec ts = {0, 50000000};
    nanosleep(&ts, NULL); /* the child has written its word */
    struct iovec mine = {&got, sizeof got}, theirs = {(void *)&word, sizeof word};
    ssize_t r = process_vm_readv(pid, &mine, 1, &theirs, 1, 0);
    close(fds[1]);
    waitpid(pid, NULL, 0);
    return r == (ssize_t)sizeof got && got == 67890;
}

/* The values do not go through the pipe (before: a copy into the pipe and
 * one out of it, 2.2-2.4 s of CPU instead of 1.15 s for `forecast info` of
 * the demo forecast): the parent copies them once out of the child's
 * memory, unless the system refuses (then all through the pipe, the same
 * values). The child is reaped, in well under the 5 s the parent would
 * wait for a child that does not end. */
Test(damaged, guarded_read_copies_values_once, .init = mkdir_tmp, .fini = rm_tmp, .timeout = 120)
{
    const char *path = tmp_path("big.nc");
    write_big_forecast(path);
    guarded_equals_direct(path, 1);
    guarded_equals_direct(path, 0);
    size_t by_pipe = 1, copied = 1;
    zm_guard_last_values(&by_pipe, &copied);
    cr_assert_gt(by_pipe, (size_t)64 << 20, "the fallback sent %zu bytes", by_pipe);
    cr_assert_eq(copied, 0);
    zm_field *f = NULL;
    int n = 0;
    zm_error e;
    double t0 = now_s();
    cr_assert_eq(zm_read_guarded(zm_read_netcdf, 1, path, NULL, &f, &n, NULL, &e), ZM_OK, "%s", e.msg);
    double took = now_s() - t0;
    size_t total = 0;
    for (int k = 0; k < n; k++) {
        total += (size_t)f[k].nt * (size_t)f[k].nlat * (size_t)f[k].nlon * sizeof(float);
        zm_field_free(&f[k]);
    }
    free(f);
    cr_assert_gt(total, (size_t)64 << 20);
    zm_guard_last_values(&by_pipe, &copied);
    if (!can_read_child_memory()) {
        cr_assert_eq(by_pipe, total);
        cr_assert_eq(copied, 0);
        cr_log_info("process_vm_readv is refused here (seccomp or ptrace_scope): the values "
                    "came through the pipe, the fallback");
    } else {
        cr_assert_eq(copied, total);
        cr_assert_eq(by_pipe, 0, "%zu bytes through the pipe", by_pipe);
    }
    cr_assert_lt(took, 4.5, "the guarded read took %.1f s", took);
    errno = 0;
    cr_assert_eq(waitpid(-1, NULL, WNOHANG), -1, "a child is left");
    cr_assert_eq(errno, ECHILD);
}

/* Field arrays of 8 MB and more ask for transparent huge pages (one page
 * fault per 2 MB instead of per 4 kB when the reader fills them): the
 * mapping that holds a big field's values is marked "hg" (madvise
 * MADV_HUGEPAGE) in /proc/self/smaps. */
static int advised_huge(const void *p)
{
    FILE *f = fopen("/proc/self/smaps", "r");
    if (!f)
        return -1;
    char line[512];
    int inside = 0, hg = 0;
    uintptr_t a = (uintptr_t)p;
    while (fgets(line, sizeof line, f)) {
        unsigned long lo, hi;
        /* a mapping's first line starts with its address range in lower
         * case hex; the others with a capitalised key */
        if (!(line[0] >= 'A' && line[0] <= 'Z') && sscanf(line, "%lx-%lx ", &lo, &hi) == 2) {
            inside = a >= lo && a < hi;
            continue;
        }
        if (inside && strncmp(line, "VmFlags:", 8) == 0) {
            hg = strstr(line, " hg") != NULL;
            break;
        }
    }
    fclose(f);
    return hg;
}

Test(damaged, big_fields_ask_for_huge_pages, .init = mkdir_tmp, .fini = rm_tmp, .timeout = 120)
{
    if (access("/sys/kernel/mm/transparent_hugepage/enabled", R_OK) != 0)
        cr_skip_test("no transparent huge pages in this kernel");
    const char *path = tmp_path("big.nc");
    write_big_forecast(path);
    zm_field *f = NULL;
    int n = 0;
    zm_error e;
    cr_assert_eq(zm_read_netcdf(path, NULL, &f, &n, NULL, &e), ZM_OK, "%s", e.msg);
    cr_assert_gt(n, 0);
    for (int k = 0; k < n; k++) {
        size_t bytes = (size_t)f[k].nt * (size_t)f[k].nlat * (size_t)f[k].nlon * sizeof(float);
        cr_assert_geq(bytes, (size_t)8 << 20);
        /* the middle of the block: inside its 2 MB-aligned interior */
        cr_assert_eq(advised_huge((const char *)f[k].data + bytes / 2), 1, "%s",
                     f[k].variable);
        zm_field_free(&f[k]);
    }
    free(f);
    /* and so do the guarded read's copies */
    cr_assert_eq(zm_read_guarded(zm_read_netcdf, 1, path, NULL, &f, &n, NULL, &e), ZM_OK, "%s", e.msg);
    for (int k = 0; k < n; k++) {
        size_t bytes = (size_t)f[k].nt * (size_t)f[k].nlat * (size_t)f[k].nlon * sizeof(float);
        cr_assert_eq(advised_huge((const char *)f[k].data + bytes / 2), 1, "%s",
                     f[k].variable);
        zm_field_free(&f[k]);
    }
    free(f);
    void *small = zm_field_data_alloc(1 << 20);
    cr_assert(small);
    free(small);
}

/* ---- the program: messages and exit codes ------------------------------ */

Test(damaged, cli_exit_codes, .init = mkdir_tmp, .fini = rm_tmp, .timeout = 60)
{
    unsigned char *m;
    size_t len = grib_message("regular_ll_sfc_grib2", &m);
    const char *cut = tmp_path("cut.grib2");
    write_bytes(cut, m, len - 10);
    free(m);
    char args[512];
    snprintf(args, sizeof args, "forecast info '%s'", cut);
    run *r = zm(args);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, cut) && strstr(r->err, "truncated"), "%s", r->err);
    free(r);
    static const unsigned char dims[16] = {'C', 'D', 'F', 1, 0, 0, 0, 0,
                                           0, 0, 0, 0x0a, 0x7f, 0xff, 0xff, 0xff};
    const char *nc = tmp_path("dims.nc");
    write_bytes(nc, dims, sizeof dims);
    snprintf(args, sizeof args, "forecast info '%s'", nc);
    r = zm(args);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, nc) && strstr(r->err, "damaged"), "%s", r->err);
    free(r);
    /* netCDF-4 (HDF5) cut short: HDF5 refuses it */
    char path[160], cmd[512];
    snprintf(path, sizeof path, "%s/era5.nc", dir);
    snprintf(cmd, sizeof cmd,
             "ncgen -k nc4 -o '%s' '%s/tests/fixtures/cdl/era5_legacy.cdl' && truncate -s 3000 "
             "'%s'",
             path, ZM_SOURCE_DIR, path);
    cr_assert_eq(system(cmd), 0);
    snprintf(args, sizeof args, "forecast info '%s'", path);
    r = zm(args);
    cr_assert_eq(r->code, 3, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, path), "%s", r->err);
    free(r);
}

/* A reader that does not answer in time: exit 7 and the message (the
 * limit from ZERMELO_READER_TIMEOUT, far below what opening takes). */
Test(damaged, cli_hung_reader_exit_7, .timeout = 60)
{
    char args[512];
    snprintf(args, sizeof args, "forecast info --help >/dev/null && ZERMELO_READER_TIMEOUT=1e-9 '%s' "
             "forecast info tests/fixtures/damaged/exit3-netcdf4-truncated.nc",
             ZM_CLI_PATH);
    run *r = zm(args);
    cr_assert_eq(r->code, 7, "exit %d: %s", r->code, r->err);
    cr_assert(strstr(r->err, "exit3-netcdf4-truncated.nc is damaged: the reader hung (no answer "
                             "within 0 s)"),
              "%s", r->err);
    free(r);
}

/* Every file of tests/fixtures/damaged (crashers and hangs the fuzzers
 * found, README "Damaged files") gives a message naming it and exit 3 (a
 * check names the damage) or 7 (the reader crashed or hung), never a
 * crash: the name's prefix says which ("exit3-", "exit7-"; "exit37-": a
 * library's invalid free that AddressSanitizer reports as a crash, 7, and
 * a plain build may survive, 3). */
Test(damaged, fixtures_from_fuzzing, .timeout = 120)
{
    DIR *d = opendir(DAMAGED_DIR);
    cr_assert(d, "no %s", DAMAGED_DIR);
    struct dirent *de;
    int n = 0;
    while ((de = readdir(d)) != NULL) {
        int want = strncmp(de->d_name, "exit3-", 6) == 0    ? 3
                   : strncmp(de->d_name, "exit7-", 6) == 0  ? 7
                   : strncmp(de->d_name, "exit37-", 7) == 0 ? 37
                                                            : -1;
        if (want < 0)
            continue;
        char args[512];
        snprintf(args, sizeof args, "forecast info tests/fixtures/damaged/%s", de->d_name);
        run *r = zm(args);
        if (want == 37) /* a library's memory error: 3 plain, 7 where it faults */
            cr_assert(r->code == 3 || r->code == 7, "%s: exit %d: %s", de->d_name, r->code,
                      r->err);
        else
            cr_assert_eq(r->code, want, "%s: exit %d: %s", de->d_name, r->code, r->err);
        cr_assert(strstr(r->err, de->d_name), "%s: %s", de->d_name, r->err);
        if (want == 7)
            cr_assert(strstr(r->err, "is damaged: the reader"), "%s: %s", de->d_name, r->err);
        free(r);
        n++;
    }
    closedir(d);
    cr_log_info("%d damaged fixtures", n);
}
