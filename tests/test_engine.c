/* Tests of the engine module: load diagram (MAN B&W lines 3, 4, 5, 7, 8, 9),
 * SFOC curve and table, fuel rate and the inverses of the engine modes.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <string.h>

#include "zermelo/engine.h"

#define G_KWH (1.0 / 3.6e9) /* 1 g/kWh in kg/J */

/* An engine with the EPA example's MCR (9363 kW), 105 rpm, SFOC_base 175 g/kWh. */
static zm_engine make_engine(void)
{
    zm_engine e;
    zm_engine_init(&e, 9.363e6, 105.0 / 60.0, 175 * G_KWH);
    return e;
}

static double sfoc_gkwh(const zm_engine *e, double load)
{
    return zm_engine_sfoc(e, load * e->mcr_power_w) / G_KWH;
}

/* The SFOC curve of Jalkanen et al. (2012): the US EPA ShipPowerModel
 * calcLoadBSFC examples (0.5, 195) -> 202.5563 and (0.7, 300) -> 301.7850
 * [PUB, 4 decimals], and two hand values in closed form, 175 (0.455 L^2 -
 * 0.710 L + 1.280): 197.914 at L = 0.25 (175 x 1.1309375 = 197.9140625)
 * and 179.375 at L = 1 (175 x 1.025) [by hand, 3 decimals]; half a unit
 * of the last printed digit as tolerance. */
Test(engine, sfoc_epa_examples)
{
    zm_engine e = make_engine();
    e.sfoc_base_kg_j = 195 * G_KWH;
    cr_assert(fabs(sfoc_gkwh(&e, 0.5) - 202.5563) < 5e-5, "%.6f", sfoc_gkwh(&e, 0.5));
    e.sfoc_base_kg_j = 300 * G_KWH;
    cr_assert(fabs(sfoc_gkwh(&e, 0.7) - 301.7850) < 5e-5, "%.6f", sfoc_gkwh(&e, 0.7));
    e.sfoc_base_kg_j = 175 * G_KWH;
    cr_assert(fabs(sfoc_gkwh(&e, 0.25) - 197.914) < 5e-4, "%.6f", sfoc_gkwh(&e, 0.25));
    cr_assert(fabs(sfoc_gkwh(&e, 1.0) - 179.375) < 5e-4, "%.6f", sfoc_gkwh(&e, 1.0));
}

/* Minimum of the Jalkanen curve at L = 0.710/0.910 = 0.7802 (often quoted
 * as 0.780), value C - B^2/(4A) = 1.00302 SFOC_base (a closed form; a
 * "0.999" sometimes quoted is a slip: the quadratic's vertex is above 1). */
Test(engine, sfoc_minimum)
{
    zm_engine e = make_engine();
    double Lmin = 0.710 / 0.910;
    cr_assert(fabs(Lmin - 0.780) < 5e-4);
    double smin = zm_engine_sfoc(&e, Lmin * e.mcr_power_w);
    cr_assert(fabs(smin / e.sfoc_base_kg_j - 1.0030219780219780) < 1e-14);
    for (double d = 1e-3; d < 0.3; d *= 3) {
        cr_assert_gt(zm_engine_sfoc(&e, (Lmin - d) * e.mcr_power_w), smin);
        cr_assert_gt(zm_engine_sfoc(&e, (Lmin + d) * e.mcr_power_w), smin);
    }
}

/* Fuel rate = SFOC P at MCR, an independent hand calculation: SFOC(1) =
 * 175 (0.455 - 0.71 + 1.28) = 179.375 g/kWh (sfoc_epa_examples), times
 * the EPA example's MCR 9363 kW = 1679.488125 kg/h exactly in decimal;
 * 1e-9 kg/h is the rounding of the unit conversions (g/kWh to kg/J and
 * back) in double. */
Test(engine, fuel_rate)
{
    zm_engine e = make_engine();
    double f = zm_engine_fuel_rate(&e, e.mcr_power_w);
    cr_assert(fabs(f * 3600 - 1679.488125) < 1e-9, "%.9f kg/h", f * 3600);
    cr_assert_eq(zm_engine_fuel_rate(&e, 0), 0);
    cr_assert_eq(zm_engine_fuel_rate(&e, -5e5), 0);
    cr_assert(isnan(zm_engine_fuel_rate(&e, NAN)));
    cr_assert(isnan(zm_engine_sfoc(&e, NAN)));
    /* negative power counts as zero load */
    cr_assert_eq(zm_engine_sfoc(&e, -1), zm_engine_sfoc(&e, 0));
}

/* Inverses against the forward functions (same formulas: rounding only). */
Test(engine, inverses_round_trip)
{
    zm_engine e = make_engine();
    zm_error err = {0};
    for (double L = 0.05; L <= 1.1 + 1e-12; L += 0.05) {
        double P = L * e.mcr_power_w, Q = -1;
        cr_assert_eq(zm_engine_power_for_fuel_rate(&e, zm_engine_fuel_rate(&e, P), &Q, &err),
                     ZM_OK, "%s", err.msg);
        cr_assert(fabs(Q / P - 1) < 1e-12, "L %.2f: %.15g vs %.15g", L, Q, P);
    }
    /* SFOC: high-load branch only; conditioning is fine away from the minimum */
    const double loads[] = {0.85, 0.95, 1.0, 1.05, 1.1};
    for (int i = 0; i < 5; i++) {
        double P = loads[i] * e.mcr_power_w, Q = -1;
        cr_assert_eq(zm_engine_power_for_sfoc(&e, zm_engine_sfoc(&e, P), &Q, &err), ZM_OK, "%s",
                     err.msg);
        cr_assert(fabs(Q / P - 1) < 1e-9, "L %.2f: %.12g vs %.12g", loads[i], Q, P);
    }
    /* a low-load SFOC maps to the high-load twin with the same SFOC */
    double Q;
    cr_assert_eq(zm_engine_power_for_sfoc(&e, zm_engine_sfoc(&e, 0.6 * e.mcr_power_w), &Q, &err),
                 ZM_OK);
    cr_assert_gt(Q, 0.7802 * e.mcr_power_w);
    cr_assert(fabs(zm_engine_sfoc(&e, Q) / zm_engine_sfoc(&e, 0.6 * e.mcr_power_w) - 1) < 1e-12);
    /* exactly the minimum: the vertex (sqrt of a rounding-level discriminant) */
    double smin = e.sfoc_base_kg_j * (1.28 - 0.71 * 0.71 / (4 * 0.455));
    cr_assert_eq(zm_engine_power_for_sfoc(&e, smin * (1 + 1e-15), &Q, &err), ZM_OK, "%s", err.msg);
    cr_assert(fabs(Q / e.mcr_power_w - 0.7802197802) < 1e-6);
    cr_assert_eq(zm_engine_power_for_fuel_rate(&e, 0, &Q, &err), ZM_OK);
    cr_assert_eq(Q, 0);
}

Test(engine, inverses_out_of_range)
{
    zm_engine e = make_engine();
    zm_error err = {0};
    double P = 0;
    double fmax = zm_engine_fuel_rate(&e, 1.10 * e.mcr_power_w);
    cr_assert_eq(zm_engine_power_for_fuel_rate(&e, 1.01 * fmax, &P, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "overload ceiling"), "%s", err.msg);
    cr_assert_eq(zm_engine_power_for_fuel_rate(&e, -1e-3, &P, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "fuel rate"), "%s", err.msg);
    cr_assert_eq(zm_engine_power_for_fuel_rate(&e, NAN, &P, &err), ZM_EINVAL);
    cr_assert_eq(zm_engine_power_for_sfoc(&e, 170 * G_KWH, &P, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "minimum"), "%s", err.msg);
    /* 1.2 MCR needs 0.455*1.44 - 0.852 + 1.28 = 1.0832 SFOC_base: beyond 110 % */
    cr_assert_eq(zm_engine_power_for_sfoc(&e, 1.0832 * e.sfoc_base_kg_j, &P, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "ceiling"), "%s", err.msg);
    cr_assert_eq(zm_engine_power_for_sfoc(&e, 0, &P, &err), ZM_EINVAL);
    cr_assert_eq(zm_engine_power_for_sfoc(&e, -1, &P, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "SFOC"), "%s", err.msg);
}

/* Tabulated SFOC (columns load_frac, sfoc_kg_j), linear between rows; values
 * are arbitrary but shaped like a shop test. */
Test(engine, sfoc_table)
{
    const double g = G_KWH;
    const double d[] = {0.25, 200 * g, 0.50, 185 * g, 0.75, 178 * g, 1.00, 182 * g, 1.10, 185 * g};
    zm_table *t = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_table_create(5, 2, d, &t, &err), ZM_OK, "%s", err.msg);
    zm_engine e = make_engine();
    e.sfoc = t;
    cr_assert_eq(zm_engine_validate(&e, &err), ZM_OK, "%s", err.msg);
    cr_assert(fabs(sfoc_gkwh(&e, 0.6) - 182.2) < 1e-9);
    cr_assert(fabs(sfoc_gkwh(&e, 0.1) - 200) < 1e-9); /* end value held */
    double P = 0;
    cr_assert_eq(zm_engine_power_for_sfoc(&e, 180 * g, &P, &err), ZM_OK, "%s", err.msg);
    cr_assert(fabs(P / e.mcr_power_w - 0.875) < 1e-12);
    cr_assert_eq(zm_engine_power_for_sfoc(&e, 178 * g, &P, &err), ZM_OK);
    cr_assert(fabs(P / e.mcr_power_w - 0.75) < 1e-12);
    cr_assert_eq(zm_engine_power_for_sfoc(&e, 177 * g, &P, &err), ZM_ERANGE);
    cr_assert_eq(zm_engine_power_for_sfoc(&e, 190 * g, &P, &err), ZM_ERANGE);
    cr_assert(strstr(err.msg, "no load"), "%s", err.msg);
    /* bisection of the table's fuel rate, to 1e-13 of the ceiling */
    for (double L = 0.1; L < 1.1; L += 0.13) {
        double Q = -1, P0 = L * e.mcr_power_w;
        cr_assert_eq(zm_engine_power_for_fuel_rate(&e, zm_engine_fuel_rate(&e, P0), &Q, &err),
                     ZM_OK);
        cr_assert(fabs(Q / P0 - 1) < 1e-10, "L %.2f", L);
    }
    zm_table_destroy(t);
}

/* Load-diagram points on each side of each line, default break points
 * (engine.h; x = n/n_A, p = P/P_A). */
Test(engine, load_diagram_lines)
{
    zm_engine e = make_engine();
    double nA = e.mcr_rev_s, PA = e.mcr_power_w;
    zm_engine_limit lim;

    /* point A */
    cr_assert_eq(zm_engine_check(&e, nA, PA, 0), ZM_LIMIT_NONE);
    cr_assert(fabs(zm_engine_max_power(&e, nA, 0, &lim) - PA) < 1e-6);
    cr_assert_eq(lim, ZM_LIMIT_POWER);

    /* line 3 (105 %) and line 9 (107 %) */
    cr_assert(fabs(zm_engine_max_rev(&e, 0) - 1.05 * nA) < 1e-12);
    cr_assert(fabs(zm_engine_max_rev(&e, 1) - 1.07 * nA) < 1e-12);
    cr_assert_eq(zm_engine_check(&e, 1.049 * nA, 0.5 * PA, 0), ZM_LIMIT_NONE);
    cr_assert_eq(zm_engine_check(&e, 1.051 * nA, 0.5 * PA, 0), ZM_LIMIT_REVS);
    cr_assert_eq(zm_engine_check(&e, 1.060 * nA, 0.5 * PA, 1), ZM_LIMIT_NONE);
    cr_assert_eq(zm_engine_check(&e, 1.071 * nA, 0.5 * PA, 1), ZM_LIMIT_REVS);
    cr_assert_eq(zm_engine_max_power(&e, 1.06 * nA, 0, &lim), 0);
    cr_assert_eq(lim, ZM_LIMIT_REVS);
    /* at the maximum speed itself (through a gear and back) power is allowed */
    e.gear_ratio = 2.7;
    double nmax = zm_engine_engine_rev(&e, zm_engine_propeller_rev(&e, zm_engine_max_rev(&e, 0)));
    cr_assert(fabs(zm_engine_max_power(&e, nmax, 0, &lim) - PA) < 1e-6);
    cr_assert_eq(zm_engine_check(&e, nmax, PA, 0), ZM_LIMIT_NONE);
    e.gear_ratio = 1;

    /* line 7 (100 %), right of A */
    cr_assert(fabs(zm_engine_max_power(&e, 1.02 * nA, 0, &lim) - PA) < 1e-6);
    cr_assert_eq(lim, ZM_LIMIT_POWER);
    cr_assert_eq(zm_engine_check(&e, 1.02 * nA, 0.99 * PA, 0), ZM_LIMIT_NONE);
    cr_assert_eq(zm_engine_check(&e, 1.02 * nA, 1.01 * PA, 0), ZM_LIMIT_POWER);
    cr_assert_eq(zm_engine_check(&e, 1.02 * nA, 1.01 * PA, 1), ZM_LIMIT_NONE);

    /* line 5 (p = x) between the corner 0.95 and A */
    cr_assert(fabs(zm_engine_max_power(&e, 0.97 * nA, 0, &lim) - 0.97 * PA) < 1e-6);
    cr_assert_eq(lim, ZM_LIMIT_TORQUE);
    cr_assert_eq(zm_engine_check(&e, 0.97 * nA, 0.965 * PA, 0), ZM_LIMIT_NONE);
    cr_assert_eq(zm_engine_check(&e, 0.97 * nA, 0.975 * PA, 0), ZM_LIMIT_TORQUE);
    /* ... overload above line 5 up to line 4 extended: 0.97^2/0.95 = 0.99042 */
    cr_assert_eq(zm_engine_check(&e, 0.97 * nA, 0.975 * PA, 1), ZM_LIMIT_NONE);
    cr_assert(fabs(zm_engine_max_power(&e, 0.97 * nA, 1, &lim) / PA - 0.97 * 0.97 / 0.95) < 1e-12);
    cr_assert_eq(lim, ZM_LIMIT_TORQUE);

    /* line 4 (p = x^2/0.95) below the corner */
    cr_assert(fabs(zm_engine_max_power(&e, 0.8 * nA, 0, &lim) / PA - 0.64 / 0.95) < 1e-12);
    cr_assert_eq(lim, ZM_LIMIT_TORQUE);
    cr_assert_eq(zm_engine_check(&e, 0.8 * nA, 0.67 * PA, 0), ZM_LIMIT_NONE);
    cr_assert_eq(zm_engine_check(&e, 0.8 * nA, 0.68 * PA, 0), ZM_LIMIT_TORQUE);
    cr_assert_eq(zm_engine_check(&e, 0.8 * nA, 0.68 * PA, 1), ZM_LIMIT_TORQUE);
    /* the corner: lines 4 and 5 meet at (0.95, 0.95) */
    cr_assert(fabs(zm_engine_max_power(&e, 0.95 * nA, 0, NULL) / PA - 0.95) < 1e-12);

    /* line 8: 110 % ceiling, reached by line 4 at x = sqrt(1.1 * 0.95) */
    cr_assert(fabs(zm_engine_max_power(&e, 1.05 * nA, 1, &lim) / PA - 1.10) < 1e-12);
    cr_assert_eq(lim, ZM_LIMIT_POWER);
    cr_assert_eq(zm_engine_check(&e, 1.05 * nA, 1.095 * PA, 1), ZM_LIMIT_NONE);
    cr_assert_eq(zm_engine_check(&e, 1.05 * nA, 1.105 * PA, 1), ZM_LIMIT_POWER);
    double xc = sqrt(1.1 * 0.95);
    zm_engine_max_power(&e, (xc - 1e-6) * nA, 1, &lim);
    cr_assert_eq(lim, ZM_LIMIT_TORQUE);
    zm_engine_max_power(&e, (xc + 1e-6) * nA, 1, &lim);
    cr_assert_eq(lim, ZM_LIMIT_POWER);

    /* points exactly on a line (a solver's result) are inside */
    double x = 0.8123;
    double Pline = zm_engine_max_power(&e, x * nA, 0, NULL);
    cr_assert_eq(zm_engine_check(&e, x * nA, Pline, 0), ZM_LIMIT_NONE);
}

/* Invariants: the propeller curve through A (line 1) lies inside the
 * continuous range; the limits grow with speed; overload contains continuous. */
Test(engine, load_diagram_invariants)
{
    zm_engine e = make_engine();
    double nA = e.mcr_rev_s, PA = e.mcr_power_w, prev = 0, prev_o = 0;
    for (double x = 0.2; x <= 1.0 + 1e-12; x += 0.01) {
        double P1 = zm_engine_propeller_law_power(&e, x * nA);
        cr_assert(fabs(P1 / PA - x * x * x) < 1e-12);
        cr_assert_eq(zm_engine_check(&e, x * nA, P1, 0), ZM_LIMIT_NONE, "x %.2f", x);
    }
    for (double x = 0.01; x <= 1.05; x += 0.005) {
        double pc = zm_engine_max_power(&e, x * nA, 0, NULL);
        double po = zm_engine_max_power(&e, x * nA, 1, NULL);
        cr_assert_geq(pc, prev);
        cr_assert_geq(po, prev_o);
        cr_assert_geq(po, pc);
        prev = pc, prev_o = po;
    }
    /* 8 % heavy running (Basic principles of ship propulsion, MAN: up to 7-8 %
     * in heavy seas) meets the torque limit before 100 % power */
    double x = 0.9, Pheavy = PA * pow(x / 0.92, 3);
    cr_assert_eq(zm_engine_check(&e, x * nA, Pheavy, 0), ZM_LIMIT_TORQUE);
}

/* EPA ShipPowerModel calcShipPwrProp(seq(10, 14, 1), 15, 9363, n = 3,
 * serviceMargin = 0) [PUB] (US EPA ShipPowerModel R package documentation,
 * 2022), printed with 3 decimals. Its
 * values equal MCR (0.94 V/V_s)^3, i.e. EPA takes the MCR speed as the
 * service speed / 0.94 (inferred from the numbers: all five agree to 4e-4 kW);
 * on line 1 the revolutions follow the speed, n/n_A = 0.94 V/V_s. */
Test(engine, propeller_law_epa)
{
    zm_engine e = make_engine();
    const double kw[] = {2304.225, 3066.923, 3981.700, 5062.381, 6322.792};
    for (int i = 0; i < 5; i++) {
        double V = 10 + i, n = 0.94 * V / 15 * e.mcr_rev_s;
        double P = zm_engine_propeller_law_power(&e, n) / 1000;
        cr_assert(fabs(P - kw[i]) < 5e-4, "%g kn: %.4f kW", V, P);
    }
}

Test(engine, minimum_speed_and_gear)
{
    zm_engine e = make_engine();
    double nA = e.mcr_rev_s;
    zm_engine_limit lim;
    cr_assert_eq(zm_engine_check(&e, -0.1 * nA, 0, 0), ZM_LIMIT_REVS_MIN);
    cr_assert_eq(zm_engine_check(&e, 0.1 * nA, 0.001 * e.mcr_power_w, 0), ZM_LIMIT_NONE);
    e.min_rev_frac = 0.3;
    cr_assert_eq(zm_engine_check(&e, 0.25 * nA, 0.01 * e.mcr_power_w, 0), ZM_LIMIT_REVS_MIN);
    cr_assert_eq(zm_engine_max_power(&e, 0.25 * nA, 1, &lim), 0);
    cr_assert_eq(lim, ZM_LIMIT_REVS_MIN);
    cr_assert_eq(zm_engine_check(&e, 0.35 * nA, 0.01 * e.mcr_power_w, 0), ZM_LIMIT_NONE);

    e.gear_ratio = 2.5;
    cr_assert(fabs(zm_engine_propeller_rev(&e, 10.0) - 4.0) < 1e-15);
    cr_assert(fabs(zm_engine_engine_rev(&e, 4.0) - 10.0) < 1e-15);
}

/* Break points other than the defaults; zero fields take the defaults. */
Test(engine, custom_break_points)
{
    zm_engine e = make_engine();
    e.torque_corner_rev_frac = 0.90;
    e.overload_mep_frac = 1.05;
    double nA = e.mcr_rev_s, PA = e.mcr_power_w;
    zm_engine_limit lim;
    /* overload at x 0.99: min(0.9801/0.90 = 1.089, 1.05*0.99 = 1.0395, 1.10) */
    cr_assert(fabs(zm_engine_max_power(&e, 0.99 * nA, 1, &lim) / PA - 1.0395) < 1e-12);
    cr_assert_eq(lim, ZM_LIMIT_TORQUE);
    /* continuous at x 0.85: line 4 = 0.7225/0.90 */
    cr_assert(fabs(zm_engine_max_power(&e, 0.85 * nA, 0, NULL) / PA - 0.7225 / 0.90) < 1e-12);

    zm_engine z = {.mcr_power_w = PA, .mcr_rev_s = nA, .gear_ratio = 1, .shaft_efficiency = 0.99,
                   .sfoc_base_kg_j = 175 * G_KWH};
    zm_engine d = make_engine();
    for (double x = 0.3; x < 1.08; x += 0.01)
        for (int o = 0; o < 2; o++)
            cr_assert_eq(zm_engine_max_power(&z, x * nA, o, NULL),
                         zm_engine_max_power(&d, x * nA, o, NULL));
    cr_assert_eq(zm_engine_validate(&z, NULL), ZM_OK);
}

Test(engine, limit_names)
{
    cr_assert_str_eq(zm_engine_limit_name(ZM_LIMIT_NONE), "none");
    cr_assert_str_eq(zm_engine_limit_name(ZM_LIMIT_POWER), "power");
    cr_assert_str_eq(zm_engine_limit_name(ZM_LIMIT_TORQUE), "torque");
    cr_assert_str_eq(zm_engine_limit_name(ZM_LIMIT_REVS), "rpm");
    cr_assert_str_eq(zm_engine_limit_name(ZM_LIMIT_REVS_MIN), "rpm-min");
    cr_assert_str_eq(zm_engine_limit_name((zm_engine_limit)99), "unknown");
}

Test(engine, validate_names_the_field)
{
    zm_error err = {0};
    struct {
        const char *needle;
        zm_engine e;
    } bad[12];
    for (int i = 0; i < 12; i++)
        bad[i].e = make_engine();
    bad[0].needle = "MCR power", bad[0].e.mcr_power_w = 0;
    bad[1].needle = "MCR revolutions", bad[1].e.mcr_rev_s = -1;
    bad[2].needle = "gear ratio", bad[2].e.gear_ratio = 0;
    bad[3].needle = "shaft efficiency", bad[3].e.shaft_efficiency = 1.2;
    bad[4].needle = "line 3", bad[4].e.max_rev_frac = 0.9;
    bad[5].needle = "line 9", bad[5].e.overload_rev_frac = 1.04;
    bad[6].needle = "lines 4/5", bad[6].e.torque_corner_rev_frac = 1.2;
    bad[7].needle = "minimum speed", bad[7].e.min_rev_frac = 1.0;
    bad[8].needle = "SFOC_base", bad[8].e.sfoc_base_kg_j = 0;
    bad[9].needle = "line 8", bad[9].e.overload_power_frac = 0.9;
    bad[10].needle = "positive", bad[10].e.torque_corner_rev_frac = -0.9;
    bad[11].needle = "NaN", bad[11].e.overload_mep_frac = NAN;
    for (int i = 0; i < 12; i++) {
        cr_assert_eq(zm_engine_validate(&bad[i].e, &err), ZM_EINVAL, "case %d", i);
        cr_assert(strstr(err.msg, bad[i].needle), "case %d: %s", i, err.msg);
    }
    zm_engine ok = make_engine();
    cr_assert_eq(zm_engine_validate(&ok, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(zm_engine_validate(NULL, &err), ZM_EINVAL);

    /* SFOC tables: one column, or a non-positive value */
    zm_table *t = NULL;
    const double d1[] = {0.5, 1.0};
    cr_assert_eq(zm_table_create(2, 1, d1, &t, NULL), ZM_OK);
    ok.sfoc = t;
    cr_assert_eq(zm_engine_validate(&ok, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "load_frac"), "%s", err.msg);
    zm_table_destroy(t);
    const double d2[] = {0.5, 180 * G_KWH, 1.0, 0.0};
    cr_assert_eq(zm_table_create(2, 2, d2, &t, NULL), ZM_OK);
    ok.sfoc = t;
    cr_assert_eq(zm_engine_validate(&ok, &err), ZM_EINVAL);
    cr_assert(strstr(err.msg, "row 2"), "%s", err.msg);
    zm_table_destroy(t);
    /* an invalid engine is refused by the inverses too */
    zm_engine z = make_engine();
    z.mcr_power_w = NAN;
    double P;
    cr_assert_eq(zm_engine_power_for_fuel_rate(&z, 0.1, &P, &err), ZM_EINVAL);
    cr_assert_eq(zm_engine_power_for_sfoc(&z, 180 * G_KWH, &P, &err), ZM_EINVAL);
}

/* NaN never slips through the limit check. */
Test(engine, check_bad_input)
{
    zm_engine e = make_engine();
    cr_assert_eq(zm_engine_check(&e, NAN, 1e6, 0), ZM_LIMIT_REVS);
    cr_assert_eq(zm_engine_check(&e, e.mcr_rev_s, NAN, 0), ZM_LIMIT_POWER);
    zm_engine_limit lim = ZM_LIMIT_NONE;
    cr_assert_eq(zm_engine_max_power(&e, NAN, 0, &lim), 0);
    cr_assert_eq(lim, ZM_LIMIT_REVS);
    cr_assert_eq(zm_engine_max_power(NULL, 1, 0, &lim), 0);
    cr_assert_eq(lim, ZM_LIMIT_POWER);
}
