/* zermelo speed: the PRESTAT result screen for one weather state.
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <string.h>

#include "cli.h"
#include "weather_opts.h"

/* The seakeeping block of PRESTAT's screen at the attainable speed (only
 * when there are waves). have = 0 when not computed; the reason is in why. */
typedef struct sk_block {
    int have;
    zm_seakeeping_result res;
    zm_criteria crit;
    char why[ZM_ERROR_MSG_LEN];
} sk_block;


static void json_force(json_w *j, const char *key, const zm_force *f)
{
    json_obj(j, key);
    json_num(j, "x_n", f->x_n, 1);
    json_num(j, "y_n", f->y_n, 1);
    json_num(j, "mz_nm", f->mz_nm, 1);
    json_obj_end(j);
}

static double deg360(double rad)
{
    double d = fmod(rad * DEG_PER_RAD, 360.0);
    return d < 0 ? d + 360 : d;
}

static void print_human(const zm_ship *ship, const zm_condition *c, const zm_speed_request *q,
                        const zm_speed_result *r, const sk_block *sk)
{
    char set[160];
    cli_describe_setting(ship, &q->engine, set, sizeof set);
    const zm_sea_state *s = &q->sea;
    printf("%s, condition %s\n", ship->name, c->name);
    printf("  engine setting     %s\n", set);
    printf("  waves              Hs %.2f m, T1 %.2f s, from %.0f deg (%.0f deg off the bow)\n",
           s->hs_m, s->t1_s, deg360(s->wave_from_rad), r->rel_wave_angle_rad * DEG_PER_RAD);
    printf("  wind               %.1f m/s from %.0f deg; relative %.1f m/s from %.0f deg off the "
           "bow\n",
           s->wind_speed_mps, deg360(s->wind_from_rad), r->rel_wind_speed_mps,
           r->rel_wind_angle_rad * DEG_PER_RAD);
    printf("  current            %.2f m/s to %.0f deg\n",
           hypot(s->current_east_mps, s->current_north_mps),
           deg360(atan2(s->current_east_mps, s->current_north_mps)));
    printf("  status             %s%s%s\n", zm_speed_status_name(r->status),
           r->limit ? ", limit: " : "", r->limit ? zm_engine_limit_name(r->limit) : "");
    printf("  speed through water %8.2f kn   (calm %.2f kn, loss %.2f kn)\n",
           r->stw_mps * ZM_KN_PER_MPS, r->calm_stw_mps * ZM_KN_PER_MPS,
           cli_nz((r->calm_stw_mps - r->stw_mps) * ZM_KN_PER_MPS, 2));
    printf("  speed over ground   %8.2f kn   course over ground %.1f deg\n",
           r->sog_mps * ZM_KN_PER_MPS, deg360(r->cog_rad));
    printf("  heading             %8.1f deg  drift %.2f deg, rudder %.2f deg\n",
           deg360(r->heading_rad), cli_nz(r->drift_rad * DEG_PER_RAD, 2),
           cli_nz(r->rudder_rad * DEG_PER_RAD, 2));
    printf("  propeller           %8.1f rpm  (engine %.1f rpm), J %.3f, K_T %.4f, 10K_Q %.4f\n",
           r->prop_rev_s * 60, r->engine_rev_s * 60, r->advance_ratio, r->kt, 10 * r->kq);
    printf("  brake power         %8.0f kW   (%.1f %% MCR), fuel %.0f kg/h\n", r->power_w / 1000,
           100 * r->power_w / ship->engine.mcr_power_w, r->fuel_kg_s * 3600);
    printf("  calm resistance     %8.1f kN   thrust %.1f kN (t %.3f, w %.3f)\n",
           r->resistance_calm_n / 1000, r->thrust_n / 1000, r->thrust_deduction, r->wake);
    printf("  forces [kN, kN, kN m]      X          Y          N\n");
    const zm_force *f[] = {&r->wave, &r->wind, &r->water, &r->rudder};
    const char *name[] = {"waves", "wind", "hull (water)", "rudder"};
    for (int i = 0; i < 4; i++)
        printf("    %-14s %12.1f %10.1f %12.1f\n", name[i], cli_nz(f[i]->x_n / 1000, 1),
               cli_nz(f[i]->y_n / 1000, 1), cli_nz(f[i]->mz_nm / 1000, 1));
    if (!sk->have) {
        printf("  seakeeping          not computed: %s\n", sk->why);
        return;
    }
    const zm_seakeeping_values *v = &sk->res.v;
    printf("  seakeeping at this speed: %s%s%s\n", zm_sk_status_name(sk->res.worst),
           sk->res.worst_criterion >= 0 ? ", worst: " : "",
           sk->res.worst_criterion >= 0 ? zm_criteria_name(sk->res.worst_criterion) : "");
    printf("    roll %.2f deg, pitch %.2f deg, heave %.2f m (significant)\n",
           v->roll_sig_rad * DEG_PER_RAD, v->pitch_sig_rad * DEG_PER_RAD, v->heave_sig_m);
    printf("    vertical acceleration FP %.3f g, bridge %.3f g; lateral bridge %.3f g (RMS)\n",
           v->acc_vert_fp_rms_mps2 / ZM_G_STANDARD, v->acc_vert_bridge_rms_mps2 / ZM_G_STANDARD,
           v->acc_lat_bridge_rms_mps2 / ZM_G_STANDARD);
    printf("    slamming %.4f, deck wetness %.4f per wave\n", v->slamming_prob,
           v->deck_wetness_prob);
}

static void seakeeping_block(const zm_ship *ship, int cond, const zm_speed_request *q,
                             const zm_speed_result *r, sk_block *b)
{
    memset(b, 0, sizeof *b);
    if (!(q->sea.hs_m > 0) || r->status == ZM_SPEED_NOT_ATTAINABLE) {
        snprintf(b->why, sizeof b->why, "%s", q->sea.hs_m > 0 ? "no attainable speed" : "no waves");
        return;
    }
    zm_seakeeping_config cfg;
    zm_error err = {0};
    if (zm_seakeeping_config_default(ship, cond, &cfg, &err) ||
        zm_criteria_for_ship(ship, cond, -1, &b->crit, &err) ||
        zm_seakeeping_evaluate(&cfg, r->stw_mps, r->heading_rad, &q->sea, &b->crit, &b->res,
                               &err)) {
        snprintf(b->why, sizeof b->why, "%s", err.msg);
        return;
    }
    b->have = 1;
}

static void json_seakeeping(json_w *j, const sk_block *b)
{
    if (!b->have) {
        json_str(j, "seakeeping_unavailable", b->why);
        return;
    }
    const zm_seakeeping_values *v = &b->res.v;
    json_obj(j, "seakeeping");
    json_num(j, "roll_sig_deg", v->roll_sig_rad * DEG_PER_RAD, 3);
    json_num(j, "pitch_sig_deg", v->pitch_sig_rad * DEG_PER_RAD, 3);
    json_num(j, "heave_sig_m", v->heave_sig_m, 3);
    json_num(j, "acc_vert_fp_rms_g", v->acc_vert_fp_rms_mps2 / ZM_G_STANDARD, 4);
    json_num(j, "acc_vert_bridge_rms_g", v->acc_vert_bridge_rms_mps2 / ZM_G_STANDARD, 4);
    json_num(j, "acc_lat_bridge_rms_g", v->acc_lat_bridge_rms_mps2 / ZM_G_STANDARD, 4);
    json_num(j, "deck_wetness_prob", v->deck_wetness_prob, 5);
    json_num(j, "slamming_prob", v->slamming_prob, 5);
    json_str(j, "status", zm_sk_status_name(b->res.worst));
    json_str(j, "worst", b->res.worst_criterion >= 0 ? zm_criteria_name(b->res.worst_criterion)
                                                     : "none");
    json_obj_end(j);
}

static void print_json(const zm_ship *ship, const zm_condition *c, const zm_speed_result *r,
                       const sk_block *sk)
{
    json_w j;
    json_begin(&j, stdout);
    json_obj(&j, NULL);
    json_str(&j, "ship", ship->name);
    json_str(&j, "condition", c->name);
    json_num(&j, "speed_kn", r->stw_mps * ZM_KN_PER_MPS, 4);
    json_num(&j, "calm_speed_kn", r->calm_stw_mps * ZM_KN_PER_MPS, 4);
    json_num(&j, "speed_loss_kn", (r->calm_stw_mps - r->stw_mps) * ZM_KN_PER_MPS, 4);
    json_num(&j, "sog_kn", r->sog_mps * ZM_KN_PER_MPS, 4);
    json_num(&j, "cog_deg", deg360(r->cog_rad), 3);
    json_num(&j, "heading_deg", deg360(r->heading_rad), 3);
    json_num(&j, "drift_deg", r->drift_rad * DEG_PER_RAD, 4);
    json_num(&j, "rudder_deg", r->rudder_rad * DEG_PER_RAD, 4);
    json_num(&j, "rpm", r->prop_rev_s * 60, 3);
    json_num(&j, "engine_rpm", r->engine_rev_s * 60, 3);
    json_num(&j, "power_kw", r->power_w / 1000, 2);
    json_num(&j, "power_pct_mcr", 100 * r->power_w / ship->engine.mcr_power_w, 3);
    json_num(&j, "fuel_kg_h", r->fuel_kg_s * 3600, 2);
    json_str(&j, "engine_limit", zm_engine_limit_name(r->limit));
    json_str(&j, "status", zm_speed_status_name(r->status));
    json_num(&j, "thrust_n", r->thrust_n, 1);
    json_num(&j, "advance_ratio", r->advance_ratio, 5);
    json_num(&j, "wake_fraction", r->wake, 5);
    json_num(&j, "thrust_deduction", r->thrust_deduction, 5);
    json_num(&j, "calm_resistance_n", r->resistance_calm_n, 1);
    json_num(&j, "rel_wind_speed_mps", r->rel_wind_speed_mps, 3);
    json_num(&j, "rel_wind_angle_deg", r->rel_wind_angle_rad * DEG_PER_RAD, 3);
    json_num(&j, "rel_wave_angle_deg", r->rel_wave_angle_rad * DEG_PER_RAD, 3);
    json_obj(&j, "forces");
    json_force(&j, "wave", &r->wave);
    json_force(&j, "wind", &r->wind);
    json_force(&j, "water", &r->water);
    json_force(&j, "rudder", &r->rudder);
    json_obj_end(&j);
    json_seakeeping(&j, sk);
    json_arr(&j, "warnings");
    for (int i = 0; i < r->warnings.count; i++)
        json_str(&j, NULL, r->warnings.text[i]);
    json_arr_end(&j);
    json_obj_end(&j);
    json_end(&j);
}

int cmd_speed(int argc, char **argv)
{
    const char *cmd = "speed";
    cli_opt o[] = {WEATHER_OPTS, {"heading", 1, 0, 0, {0}, 0}, {"track", 1, 0, 0, {0}, 0}};
    int n = (int)(sizeof o / sizeof o[0]), help;
    int rc = cli_parse(cmd, argc, argv, o, n, &help);
    if (rc)
        return rc;
    if (help) {
        printf(
            "usage: zermelo speed --ship FILE [--condition NAME] (--heading DEG | --track DEG)\n"
            "         [--hs M --t1 S --wave-from DEG] [--wind MPS --wind-from DEG]\n"
            "         [--current MPS --current-to DEG]\n"
            "         [--engine rpm=N|power=P%%|power=PkW|sfoc=G|fuel=Fkg/h|speed=Vkn]\n"
            "         [--overload] [--json]\n"
            "Attainable speed through water where resistance in the weather balances thrust,\n"
            "with drift, rudder angle, revolutions, power and fuel (PRESTAT). Directions are\n"
            "true, clockwise from north; waves and wind 'from', current 'to'. --track solves\n"
            "for the heading that makes good the course over ground. Default engine setting:\n"
            "the ship file's service rating. --overload allows the overload range.\n");
        return EXIT_OK;
    }
    cli_opt *hd = cli_get(o, n, "heading"), *tr = cli_get(o, n, "track");
    if (!!hd->value == !!tr->value) {
        fprintf(stderr, "zermelo %s: give exactly one of --heading DEG and --track DEG\n", cmd);
        return EXIT_USAGE;
    }
    double dir;
    if ((rc = cli_number(cmd, hd->value ? "heading" : "track", hd->value ? hd->value : tr->value,
                         &dir)))
        return rc;
    zm_speed_request q;
    memset(&q, 0, sizeof q);
    if ((rc = weather_from_opts(cmd, o, n, &q.sea)))
        return rc;
    zm_ship *ship = NULL;
    if ((rc = cli_load_ship(cmd, cli_get(o, n, "ship")->value, cli_get(o, n, "condition")->value,
                            &ship, &q.condition)))
        return rc;
    if ((rc = engine_from_opts(cmd, o, n, ship, &q.engine))) {
        zm_ship_destroy(ship);
        return rc;
    }
    q.ship = ship;
    q.heading_rad = dir / DEG_PER_RAD;
    q.solve_track = tr->value != NULL;
    q.want_calm = 1;
    zm_speed_result r;
    zm_error err = {0};
    rc = zm_speed_solve(&q, &r, &err);
    cli_print_warnings(cmd, &r.warnings);
    if (rc) {
        zm_ship_destroy(ship);
        return cli_fail(cmd, rc, &err);
    }
    sk_block sk;
    seakeeping_block(ship, q.condition, &q, &r, &sk);
    if (cli_get(o, n, "json")->count)
        print_json(ship, &ship->cond[q.condition], &r, &sk);
    else
        print_human(ship, &ship->cond[q.condition], &q, &r, &sk);
    int code = r.status == ZM_SPEED_NOT_ATTAINABLE ? EXIT_UNATTAINABLE : EXIT_OK;
    zm_ship_destroy(ship);
    return code;
}
