/* zermelo bench: throughput of the speed solver on this machine (a report,
 * not a test).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <string.h>
#include <sys/utsname.h>
#include <time.h>

#include "cli.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void machine(char *buf, size_t len)
{
    struct utsname u;
    char model[128] = "unknown CPU";
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (f) {
        char line[256];
        while (fgets(line, sizeof line, f))
            if (strncmp(line, "model name", 10) == 0) {
                char *c = strchr(line, ':');
                if (c) {
                    snprintf(model, sizeof model, "%s", c + 2);
                    model[strcspn(model, "\n")] = '\0';
                }
                break;
            }
        fclose(f);
    }
    if (uname(&u) == 0)
        snprintf(buf, len, "%s, %s %s", model, u.sysname, u.machine);
    else
        snprintf(buf, len, "%s", model);
}

/* Full solver: solves per second over Hs 0-8 m and waves from 0-180 deg
 * off the bow, wind rising with the sea. */
static void bench_solver(const zm_speed_request *q0, double seconds)
{
    zm_speed_request q = *q0;
    long solves = 0, failures = 0;
    double t0 = now_s(), t = t0;
    while (t - t0 < seconds) {
        for (int hs = 0; hs <= 8; hs++)
            for (int a = 0; a <= 180; a += 30) {
                q.sea.hs_m = hs;
                q.sea.t1_s = 3.86 * sqrt((double)hs);
                q.sea.wave_from_rad = a / DEG_PER_RAD;
                q.sea.wind_speed_mps = 3.0 * hs; /* rising with the sea */
                q.sea.wind_from_rad = q.sea.wave_from_rad;
                zm_speed_result r;
                zm_error err = {0};
                if (zm_speed_solve(&q, &r, &err))
                    failures++;
                solves++;
            }
        t = now_s();
    }
    double dt = t - t0;
    printf("full solver: %ld solves in %.2f s = %.0f solves/s (%ld failed)\n", solves, dt,
           (double)solves / dt, failures);
}

enum { NSEA = 4096 };

/* A fixed set of sea states and headings (a 64-bit LCG, Knuth's MMIX
 * constants, from a fixed seed): the same on every run. */
static void bench_seas(zm_sea_state *seas, double *heads)
{
    unsigned long long x = 2385;
    for (int i = 0; i < NSEA; i++) {
        double r[6];
        for (int k = 0; k < 6; k++) {
            x = x * 6364136223846793005ULL + 1442695040888963407ULL;
            r[k] = (double)(x >> 11) / 9007199254740992.0;
        }
        seas[i].hs_m = 8 * r[0];
        seas[i].t1_s = fmax(2.5, 3.2 * sqrt(seas[i].hs_m)) + 6 * r[1];
        seas[i].wave_from_rad = 2 * M_PI * r[2];
        seas[i].wind_speed_mps = 25 * r[3];
        seas[i].wind_from_rad = seas[i].wave_from_rad + 0.5 * (r[4] - 0.5);
        seas[i].current_east_mps = 0.5 * (r[5] - 0.5);
        seas[i].current_north_mps = 0.3 * (r[4] - 0.5);
        heads[i] = 2 * M_PI * r[5];
    }
}

/* Response model: build once, then evaluate over the sea states (as the
 * router would, edge after edge), by heading and by course over ground. */
static int bench_response(const zm_ship *ship, int ci, const zm_engine_setting *set,
                          const zm_sea_state *seas, const double *heads, double seconds,
                          double *sink)
{
    zm_response *m = NULL;
    zm_error err = {0};
    double tb = now_s();
    int rc = zm_response_build(ship, ci, set, &m, &err);
    if (rc)
        return cli_fail("bench", rc, &err);
    printf("response model: built in %.2f s\n", now_s() - tb);
    for (int track = 0; track < 2; track++) {
        long evals = 0, outside = 0;
        double t0 = now_s(), t = t0, speed = 0;
        while (t - t0 < seconds) {
            for (int i = 0; i < NSEA; i++) {
                zm_response_point p;
                if (track) {
                    /* the heading found by iterating on the crab angle */
                    zm_response_eval_track(m, &seas[i], heads[i], &p);
                    *sink += p.sog_mps;
                } else {
                    zm_response_eval(m, &seas[i], heads[i], &p);
                    speed += p.stw_mps;
                }
                outside += p.status == ZM_RESPONSE_OUTSIDE;
            }
            evals += NSEA;
            t = now_s();
        }
        double dt = t - t0;
        if (track)
            printf("response model, course over ground: %ld evaluations in %.2f s = %.0f "
                   "evaluations/s (%.1f %% outside the tables)\n",
                   evals, dt, (double)evals / dt, 100.0 * (double)outside / (double)evals);
        else
            printf("response model: %ld evaluations in %.2f s = %.0f evaluations/s (%.1f %% "
                   "outside the tables; mean speed %.2f kn)\n",
                   evals, dt, (double)evals / dt, 100.0 * (double)outside / (double)evals,
                   speed / (double)evals * ZM_KN_PER_MPS);
        *sink += speed;
    }
    zm_response_destroy(m);
    return EXIT_OK;
}

/* Seakeeping: full spectral evaluations at 6 m/s, and the fast tables on
 * the leg evaluator's grid (zm_leg_seakeeping_tables) up to 7.5 m/s. */
static int bench_seakeeping(const zm_ship *ship, int ci, const zm_sea_state *seas,
                            const double *heads, double seconds, double *sink)
{
    zm_seakeeping_config skc;
    zm_criteria crit;
    zm_error err = {0};
    int rc;
    if ((rc = zm_seakeeping_config_default(ship, ci, &skc, &err)) ||
        (rc = zm_criteria_for_ship(ship, ci, -1, &crit, &err)))
        return cli_fail("bench", rc, &err);
    long nsk = 0;
    double t0 = now_s(), t = t0;
    while (t - t0 < seconds) {
        for (int i = 0; i < 64; i++) {
            zm_seakeeping_result sr;
            zm_sea_state sea = seas[i];
            if (sea.hs_m <= 0)
                continue;
            if (zm_seakeeping_evaluate(&skc, 6.0, heads[i], &sea, &crit, &sr, &err) == ZM_OK)
                *sink += sr.v.heave_sig_m;
            nsk++;
        }
        t = now_s();
    }
    double dt = t - t0;
    printf("seakeeping, full: %ld evaluations in %.2f s = %.0f evaluations/s\n", nsk, dt,
           (double)nsk / dt);
    zm_sk_table *skt = NULL;
    double tb = now_s();
    if ((rc = zm_leg_seakeeping_tables(&skc, 7.5, &skt, &err)))
        return cli_fail("bench", rc, &err);
    printf("seakeeping tables: built in %.2f s\n", now_s() - tb);
    long nfast = 0;
    t0 = t = now_s();
    while (t - t0 < seconds) {
        for (int i = 0; i < NSEA; i++) {
            zm_seakeeping_values v;
            zm_sk_table_eval(skt, 6.0, seas[i].hs_m, seas[i].t1_s, heads[i] - M_PI, &v);
            *sink += v.slamming_prob;
        }
        nfast += NSEA;
        t = now_s();
    }
    dt = t - t0;
    printf("seakeeping tables: %ld evaluations in %.2f s = %.0f evaluations/s\n", nfast, dt,
           (double)nfast / dt);
    zm_sk_table_destroy(skt);
    return EXIT_OK;
}

int cmd_bench(int argc, char **argv)
{
    const char *cmd = "bench";
    cli_opt o[] = {{"ship", 1, 0, 0, {0}, 0}, {"seconds", 1, 0, 0, {0}, 0}};
    int n = (int)(sizeof o / sizeof o[0]), help;
    int rc = cli_parse(cmd, argc, argv, o, n, &help);
    if (rc)
        return rc;
    if (help) {
        printf("usage: zermelo bench [speed] [--ship FILE] [--seconds S]\n"
               "Full speed-solver solves per second on one core over a set of sea states\n"
               "(Hs 0-8 m, T1 = 3.86 sqrt(Hs), waves and wind from 0-180 deg off the bow).\n");
        return EXIT_OK;
    }
    const char *path = o[0].value ? o[0].value : "ships/bulker-185.ship";
    double seconds = 2;
    if (o[1].value && (rc = cli_number(cmd, "seconds", o[1].value, &seconds)))
        return rc;
    zm_ship *ship = NULL;
    int ci;
    if ((rc = cli_load_ship(cmd, path, NULL, &ship, &ci)))
        return rc;
    char mach[512];
    machine(mach, sizeof mach);
    printf("machine: %s, 1 thread\n", mach);
    printf("ship: %s (%s), condition %s, service rating\n", ship->name, path, ship->cond[ci].name);
    zm_speed_request q;
    memset(&q, 0, sizeof q);
    q.ship = ship;
    q.condition = ci;
    q.engine = zm_speed_default_setting(ship);
    bench_solver(&q, seconds);
    static zm_sea_state seas[NSEA];
    static double heads[NSEA];
    bench_seas(seas, heads);
    double sink = 0;
    if (!(rc = bench_response(ship, ci, &q.engine, seas, heads, seconds, &sink)) &&
        !(rc = bench_seakeeping(ship, ci, seas, heads, seconds, &sink))) {
        if (!isfinite(sink))
            printf("(non-finite checksum)\n");
        rc = bench_forecast(seconds);
    }
    zm_ship_destroy(ship);
    return rc;
}
