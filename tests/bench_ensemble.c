/* make bench: the 51-member ensemble (issue 17's target: all members
 * available to the router within 1.5 GB and 10 s). ECMWF ENS files in
 * ECMWF's layout (one GRIB2 file per step holding the control and the 50
 * perturbed members; enfo: 10u/10v, waef: swh, mwp, mwd; steps 3-hourly to
 * 144 h, then 6-hourly to 240 h: 65 steps), 0.25 deg, as a MARS area subset
 * (area=60/-80/35/5, the regional GRIB2 a licensed ENS user retrieves; the
 * global files, 51 x 65 x 5 fields of 1440 x 721 points, would be about 33
 * GB), written once under DIR/ens51 (kept between runs, regenerated when
 * missing) with the analytic fields of tests/support/analytic.h. Then the
 * set-up of a trans-Atlantic voyage (Southampton 50.8N 1.3W -> New York
 * 40.5N 73.9W, 10 days): zm_ensemble_open with the voyage's box and
 * window, timed, with the peak memory of this process and of the reader
 * children, and a check that every member samples its own analytic wind.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "../src/weather/file_guard.h"
#include "support/analytic.h"
#include "support/ens_files.h"
#include "zermelo/ensemble.h"

#define NMEM 51
#define NSTEP 65
/* 2026-01-10T00:00Z (date -u -d 2026-01-10T00:00Z +%s) */
#define BASE_S 1768003200.0

static const zt_ens_grid AREA = {60.0, -80.0, 0.25, 101, 341};

static long step_h(int k)
{
    return k <= 48 ? 3L * k : 144L + 6L * (k - 48);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && st.st_size > 0;
}

/* The 130 files (65 steps x enfo, waef); written where missing. */
static int make_files(const char *dir, char (*files)[512], double *gen_s, double *bytes)
{
    int numbers[NMEM];
    for (int m = 0; m < NMEM; m++)
        numbers[m] = m;
    double t0 = now_s();
    *bytes = 0;
    int n = 0, made = 0;
    for (int k = 0; k < NSTEP; k++)
        for (int w = 0; w < 2; w++) {
            zt_ens_ecmwf_name(files[n], 512, dir, BASE_S, step_h(k), w ? "waef" : "enfo");
            if (!exists(files[n])) {
                char tmp[600];
                snprintf(tmp, sizeof tmp, "%s.part", files[n]);
                unlink(tmp);
                zt_ens_step s = {&AREA, numbers, NMEM, NMEM, 98, !w, w, BASE_S, step_h(k), 16, 0};
                if (zt_ens_write_grib_step(tmp, &s) || rename(tmp, files[n])) {
                    fprintf(stderr, "ensbench: %s: %s\n", files[n], zt_ens_error);
                    return -1;
                }
                made++;
            }
            struct stat st;
            stat(files[n], &st);
            *bytes += (double)st.st_size;
            n++;
        }
    *gen_s = made ? now_s() - t0 : 0;
    return n;
}

int main(int argc, char **argv)
{
    const char *base = argc > 1 ? argv[1] : "build/bench-data";
    char dir[400];
    snprintf(dir, sizeof dir, "%s/ens51", base);
    mkdir(base, 0777);
    mkdir(dir, 0777);
    static char files[2 * NSTEP][512];
    const char *list[2 * NSTEP];
    double gen_s, bytes;
    int nf = make_files(dir, files, &gen_s, &bytes);
    if (nf < 0)
        return 1;
    for (int k = 0; k < nf; k++)
        list[k] = files[k];
    /* profiling aids: ENSBENCH_FILES=N reads only the first N files,
     * ENSBENCH_UNGUARDED=1 reads in this process (the files are ours) */
    const char *lim = getenv("ENSBENCH_FILES");
    if (lim && atoi(lim) > 0 && atoi(lim) < nf)
        nf = atoi(lim);
    /* ENSBENCH_CHILDREN=N: N reader children at once (default: as many as
     * processors online, at most ZM_GUARD_MAX_CHILDREN) */
    const char *nch = getenv("ENSBENCH_CHILDREN");
    if (nch && atoi(nch) > 0)
        zm_guard_set_children(atoi(nch));
    const char *ung = getenv("ENSBENCH_UNGUARDED");
    if (ung && atoi(ung))
        zm_forecast_set_guard(0, 0, 0);
    printf("== ensemble: 51 members (ECMWF ENS layout, MARS area subset 60/-80/35/5 at 0.25 deg, "
           "%d files, %.2f GB%s)\n",
           nf, bytes / 1e9, gen_s > 0 ? ", just generated" : "");
    if (gen_s > 0)
        printf("generated in %.1f s\n", gen_s);
    /* The voyage's box: the two ports and the great circle between them
     * (its vertex near 52.4N) with 2 deg of margin; 10 days from the base
     * time (a 3100 nm voyage at 14 kn takes 9.2 days). */
    zm_forecast_options o;
    memset(&o, 0, sizeof o);
    o.region.lat_min_deg = 38.5;
    o.region.lat_max_deg = 54.5;
    o.region.lon_min_deg = -75.9;
    o.region.lon_max_deg = 0.7;
    o.region.t_start_s = BASE_S;
    o.region.t_end_s = BASE_S + 240 * 3600.0;
    static zm_corridor cor;
    /* the voyage's corridor, as the router reads (surroundings.c: 1.3 x the
     * calm speed of a 14-15 kn ship + 2.5 m/s of current, 2 deg half-width);
     * ENSBENCH_BOX=1: the whole box instead */
    int box_only = getenv("ENSBENCH_BOX") && atoi(getenv("ENSBENCH_BOX"));
    printf("read: %s\n", box_only ? "the voyage's box (ENSBENCH_BOX=1)"
                                  : "the voyage's corridor within its box (as route reads)");
    if (!box_only) {
        cor.npoints = 2;
        cor.lat_deg[0] = 50.8, cor.lon_deg[0] = -1.3;
        cor.lat_deg[1] = 40.5, cor.lon_deg[1] = -73.9;
        cor.half_width_m = 2.0 * 3.14159265358979 / 180 * ZM_CORRIDOR_EARTH_RADIUS_M;
        cor.t_depart_s = BASE_S;
        cor.max_sog_mps = 1.3 * 7.9 + 2.5;
        cor.start_radius_m = 50e3;
        o.corridor = &cor;
        o.drop_other_periods = 1;
    }
    zm_ensemble *e = NULL;
    zm_warnings w = {0};
    zm_error err = {0};
    double t0 = now_s();
    int rc = zm_ensemble_open(list, nf, &o, 0, &e, &w, &err);
    double setup = now_s() - t0;
    if (rc) {
        fprintf(stderr, "ensbench: %s\n", err.msg);
        return 1;
    }
    size_t held = 0;
    for (int k = 0; k < zm_ensemble_count(e); k++)
        held += zm_forecast_bytes(zm_ensemble_member(e, k));
    printf("held by the members' forecasts: %.0f MB\n", (double)held / 1e6);
    struct rusage self, kids;
    getrusage(RUSAGE_SELF, &self);
    getrusage(RUSAGE_CHILDREN, &kids);
    const zm_field *u = zm_forecast_field(zm_ensemble_member(e, 0), ZM_ROLE_WIND_U);
    size_t values = 0;
    for (int k = 0; k < zm_ensemble_count(e); k++)
        for (int r = 0; r < ZM_ROLE_COUNT; r++) {
            const zm_field *f = zm_forecast_field(zm_ensemble_member(e, k), (zm_field_role)r);
            if (f)
                values += (size_t)f->nt * (size_t)f->nlat * (size_t)f->nlon;
        }
    printf("members %d (stated %d), per member %d steps of %d x %d points, %d roles\n",
           zm_ensemble_count(e), zm_ensemble_stated_size(e), u->nt, u->nlat, u->nlon,
           (int)(values / ((size_t)zm_ensemble_count(e) * (size_t)u->nt * (size_t)u->nlat *
                           (size_t)u->nlon)));
    printf("set-up (open, read, distribute all members) %.2f s (target 10 s; %d reader children "
           "at once)\n",
           setup, zm_guard_children(nf));
    printf("peak memory %.0f MB (target 1500 MB; field values %.0f MB; the reader children's "
           "peak %.0f MB)\n",
           (double)self.ru_maxrss / 1024.0, 4.0 * (double)values / 1e6,
           (double)kids.ru_maxrss / 1024.0);
    /* every member its own wind: zt_analytic of that member at a node;
     * 16-bit packing: 28 m/s / 2^16 = 4e-4 m/s */
    double t = BASE_S + 51 * 3600.0, worst = 0;
    for (int k = 0; k < zm_ensemble_count(e); k++) {
        double v = 0;
        zm_forecast_sample_role(zm_ensemble_member(e, k), ZM_ROLE_WIND_U, t, 48.0, -30.0, &v);
        worst = fmax(
            worst, fabs(v - zt_analytic(ZM_ROLE_WIND_U, zm_ensemble_number(e, k), t, 48.0, -30.0)));
    }
    printf("members sampled against their analytic wind: worst error %.2g m/s%s\n", worst,
           worst < 1e-3 ? "" : " (WRONG)");
    zm_ensemble_destroy(e);
    return worst < 1e-3 ? 0 : 1;
}
