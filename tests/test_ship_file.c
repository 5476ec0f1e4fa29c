/* Tests of ship files: SI values and defaults of valid files, condition
 * overrides, every error path (code and "file:line: [section] key"), warnings,
 * and a mutation fuzz that must never crash.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <dirent.h>
#include <float.h>
#include <gsl/gsl_const_mksa.h>
#include <gsl/gsl_math.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "zermelo/ship.h"
#include "zermelo/ship_file.h"
#include "zermelo/engine.h"
#include "zermelo/wind.h"
#include "helpers.h"

#define FIX ZM_SOURCE_DIR "/tests/fixtures/ships/"

/* A unit conversion is one multiplication by a constant factor: the result
 * is within 2 ulp of the same product written out here. */
static int near(double got, double want)
{
    return fabs(got - want) <= 2 * DBL_EPSILON * fabs(want);
}
#define assert_near(got, want)                                                                     \
    cr_assert(near((got), (want)), "%s = %.17g, want %.17g", #got, (double)(got), (double)(want))
#define assert_unset(x) cr_assert(!zm_is_set(x), "%s = %g, want ZM_UNSET", #x, (double)(x))

/* ------------------------------------------------------------ helpers */

/* text with the first `old` replaced by `new_` (old must occur). */
static char *replace(const char *text, const char *old, const char *new_)
{
    const char *p = strstr(text, old);
    cr_assert(p, "'%s' not in the base file", old);
    size_t a = (size_t)(p - text), lo = strlen(old), ln = strlen(new_);
    char *s = malloc(strlen(text) - lo + ln + 1);
    memcpy(s, text, a);
    memcpy(s + a, new_, ln);
    strcpy(s + a + ln, p + lo);
    return s;
}

/* text without the part from `from` up to (not including) `to`. */
static char *cut(const char *text, const char *from, const char *to)
{
    const char *p = strstr(text, from), *q = p ? strstr(p, to) : NULL;
    cr_assert(p && q, "markers '%s'/'%s' not in the base file", from, to);
    char *s = malloc(strlen(text) + 1);
    memcpy(s, text, (size_t)(p - text));
    strcpy(s + (p - text), q);
    return s;
}

/* 1-based line of the first occurrence of needle. */
static int line_of(const char *text, const char *needle)
{
    const char *p = strstr(text, needle);
    cr_assert(p, "'%s' not found", needle);
    int line = 1;
    for (const char *q = text; q < p; q++)
        line += *q == '\n';
    return line;
}

static const char *const TABLES[] = {"valid-resistance.csv", "valid-wind.csv", "valid-ktkq.csv",
                                     "valid-sfoc.csv", "table-bad-order.csv"};

/* A fresh folder under /tmp with copies of the fixture tables. */
static void make_dir(char dir[64])
{
    temp_dir_make(dir, 64, "shipfile");
    for (size_t i = 0; i < sizeof TABLES / sizeof TABLES[0]; i++) {
        char src[512], dst[128];
        snprintf(src, sizeof src, FIX "%s", TABLES[i]);
        snprintf(dst, sizeof dst, "%s/%s", dir, TABLES[i]);
        char *t = read_text(src);
        write_text(dst, t);
        free(t);
    }
}

static void remove_dir(const char *dir)
{
    temp_dir_remove(dir);
}

/* Writes text as dir/name and loads it. */
static int load_text(const char *dir, const char *name, const char *text, zm_ship **ship,
                     zm_warnings *w, zm_error *e)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    write_text(path, text);
    zm_warnings_clear(w);
    zm_error_clear(e);
    return zm_ship_load(path, ship, w, e);
}

/* ------------------------------------------------------ valid files */

Test(ship_file, valid_file_in_si_units)
{
    zm_ship *s;
    zm_warnings w = {0};
    zm_error e = {0};
    int rc = zm_ship_load(FIX "valid.ship", &s, &w, &e);
    cr_assert_eq(rc, ZM_OK, "%s", e.msg);
    cr_assert_eq(w.count, 0, "unexpected warning: %s", w.text[0]);

    cr_assert_str_eq(s->name, "HM1982 example");
    cr_assert_str_eq(s->type, "general cargo");
    cr_assert(strstr(s->path, "valid.ship"));
    assert_near(s->deadweight_t, 25000.0);
    /* kn -> m/s with GSL's knot; 1 kn = 1852 m / 3600 s by definition, which
     * GSL gives to 12 digits (5.14444444444e-1): relative 1e-11. H&M 1982
     * print 25 kn = 12.861 m/s. */
    assert_near(s->service_speed_mps, 25 * GSL_CONST_MKSA_KNOT);
    cr_assert_float_eq(s->service_speed_mps, 25 * 1852.0 / 3600.0, 1e-11 * 12.9);
    cr_assert_float_eq(s->service_speed_mps, 12.861, 5e-4, "H&M's value has 3 decimals");
    cr_assert_eq(s->resistance_method, ZM_RES_TABLE);
    cr_assert_eq(s->waves.method, ZM_RAW_STAWAVE2);
    cr_assert_eq(s->waves.spectrum, ZM_SPECTRUM_JONSWAP);
    cr_assert_eq(s->waves.spreading, ZM_SPREADING_NONE);
    assert_near(s->water.rho_kg_m3, 1026.0);
    assert_near(s->water.nu_m2_s, 1.1e-6);

    cr_assert_eq(s->ncond, 2);
    cr_assert_str_eq(s->cond[0].name, "loaded");
    cr_assert_str_eq(s->cond[1].name, "ballast");
    cr_assert_eq(s->default_condition, 1, "default_condition = ballast");

    const zm_hull *h = &s->cond[0].hull; /* H&M 1982 example values (sec. 5) */
    assert_near(h->lpp_m, 200.0);
    assert_near(h->lwl_m, 205.0);
    assert_near(h->loa_m, 210.0);
    assert_near(h->beam_m, 32.0);
    assert_near(h->draught_fore_m, 10.0);
    assert_near(h->draught_aft_m, 10.0);
    assert_near(h->displacement_m3, 37500.0);
    assert_near(h->lcb_pct, -0.75); /* stays a percentage (Holtrop's lcb) */
    assert_near(h->cm, 0.98);
    assert_near(h->cwp, 0.75);
    assert_near(h->bulb_area_m2, 20.0);
    assert_near(h->bulb_centre_m, 4.0);
    assert_near(h->transom_area_m2, 16.0);
    assert_near(h->wetted_surface_m2, 7381.45);
    assert_near(h->half_entrance_rad, 12.08 * (M_PI / 180.0));
    cr_assert_float_eq(h->half_entrance_rad, 0.21083577, 1e-8, "12.08 deg in rad, 8 digits");
    assert_near(h->stern_coefficient, 10.0);
    assert_near(h->appendage_area_m2, 50.0);
    assert_near(h->appendage_k2, 1.5);
    assert_near(h->roughness_m, 200e-6); /* um -> m */
    assert_near(h->entrance_length_m, 70.0);
    assert_near(h->run_length_m, 81.385);
    assert_near(h->kyy, 0.26);
    assert_near(h->kxx, 0.36);
    assert_near(h->gm_m, 2.5);
    cr_assert_eq(h->screws, 1);
    assert_near(s->cond[0].freeboard_fp_m, 8.0);

    const zm_windage *wd = &s->cond[0].windage;
    assert_near(wd->loa_m, 210.0); /* from the hull */
    assert_near(wd->beam_m, 32.0);
    assert_near(wd->frontal_area_m2, 800.0);
    assert_near(wd->lateral_area_m2, 2600.0);
    assert_near(wd->superstructure_lateral_area_m2, 700.0);
    assert_near(wd->lateral_centroid_x_m, -12.5);
    assert_near(wd->lateral_centroid_height_m, 9.5);
    assert_near(wd->bridge_height_m, 30.0);
    cr_assert_eq(wd->blendermann_type, 3);
    assert_near(wd->wind_height_m, 10.0);
    cr_assert_not_null(wd->coefficients);

    const zm_propeller *p = &s->propeller;
    assert_near(p->diameter_m, 8.0);
    assert_near(p->pitch_ratio, 1.0);
    assert_near(p->area_ratio, 0.7);
    cr_assert_eq(p->blades, 4);
    assert_near(p->x_m, -97.0);
    assert_near(p->shaft_height_m, 4.4);
    assert_near(s->interaction.wake, 0.25);
    assert_near(s->interaction.thrust_deduction, 0.17);
    assert_near(s->interaction.eta_r, 0.99);

    const zm_rudder *r = &s->rudder;
    assert_near(r->area_m2, 45.0);
    assert_near(r->span_m, 9.0);
    assert_near(r->x_m, -99.0);
    assert_near(r->max_angle_rad, 35 * (M_PI / 180.0));
    assert_near(r->t_r, 0.3);
    assert_near(r->a_h, 0.25);
    assert_near(r->x_h_ratio, -0.45);
    assert_near(r->gamma_r, 0.4);
    assert_near(r->epsilon, 1.09);
    assert_near(r->kappa, 0.5);
    assert_near(r->l_r_ratio, -0.9);
    assert_near(s->derivatives.xvv, -0.04);
    assert_near(s->derivatives.xvvvv, 0.77);
    assert_near(s->derivatives.yv, -0.31);
    assert_near(s->derivatives.yvvv, -1.6);
    assert_near(s->derivatives.nv, -0.14);
    assert_near(s->derivatives.nvvv, -0.03);

    const zm_engine *en = &s->engine;
    assert_near(en->mcr_power_w, 32000e3);    /* kW -> W */
    assert_near(en->mcr_rev_s, 105.0 / 60.0); /* rpm -> rev/s */
    assert_near(en->gear_ratio, 1.0);
    assert_near(en->shaft_efficiency, 0.98);
    assert_near(en->service_power_frac, 0.85); /* % -> fraction */
    assert_near(en->max_rev_frac, 1.05);
    assert_near(en->overload_rev_frac, 1.07);
    assert_near(en->overload_power_frac, 1.10);
    /* 1 g/kWh = 1e-3 kg / 3.6e6 J (engine.h: 2.7778e-10 kg/J): 171 -> 4.75e-8 */
    assert_near(en->sfoc_base_kg_j, 4.75e-8);
    assert_near(en->co2_per_fuel, 3.206);
    cr_assert_not_null(en->sfoc);

    zm_ship_destroy(s);
}

Test(ship_file, tables_converted_and_owned)
{
    zm_ship *s;
    zm_error e;
    cr_assert_eq(zm_ship_load(FIX "valid.ship", &s, NULL, &e), ZM_OK, "%s", e.msg);

    /* resistance: speed_kn, resistance_kn -> speed_mps, total_n */
    const zm_table *rc = s->resistance_curve;
    cr_assert_not_null(rc);
    cr_assert_eq(rc->rows, 3);
    cr_assert_eq(rc->cols, 2);
    cr_assert_str_eq(rc->names[0], "speed_mps");
    cr_assert_str_eq(rc->names[1], "total_n");
    assert_near(zm_table_at(rc, 0, 0), 15 * GSL_CONST_MKSA_KNOT);
    assert_near(zm_table_at(rc, 0, 1), 514.1e3);
    assert_near(zm_table_at(rc, 2, 1), 1793.26e3); /* H&M 1982 R_T at 25 kn [PUB] */
    int out = 0;
    /* half-way between 20 and 25 kn: (948.7 + 1793.26)/2 kN, linear */
    cr_assert_float_eq(zm_table_eval(rc, 1, 22.5 * GSL_CONST_MKSA_KNOT, &out),
                       0.5 * (948.7e3 + 1793.26e3), 1e-6, "interpolation rounding on 1e6 N");
    cr_assert_eq(out, 0);

    /* wind: angle stays in degrees (wind.h contract: angle_deg, cx, cy, cn) */
    const zm_table *wt = s->cond[0].windage.coefficients;
    cr_assert_eq(wt->rows, 7);
    cr_assert_eq(wt->cols, 4);
    cr_assert_str_eq(wt->names[ZM_WIND_COL_ANGLE], "angle_deg");
    assert_near(zm_table_at(wt, 6, 0), 180.0);
    assert_near(zm_table_at(wt, 1, ZM_WIND_COL_CY), 0.5128);
    cr_assert_eq(s->cond[1].windage.coefficients, wt, "same file, one table");

    /* K_T/K_Q: j, kt, kq; the extra eta0 column dropped */
    const zm_table *kt = s->propeller.kt_kq;
    cr_assert_eq(kt->cols, 3);
    cr_assert_eq(kt->rows, 4);
    assert_near(zm_table_at(kt, 2, 2), 0.0300);

    /* SFOC: load_pct, sfoc_g_kwh -> load_frac, sfoc_kg_j */
    const zm_table *sf = s->engine.sfoc;
    cr_assert_str_eq(sf->names[0], "load_frac");
    cr_assert_str_eq(sf->names[1], "sfoc_kg_j");
    assert_near(zm_table_at(sf, 2, 0), 75 * 0.01);
    assert_near(zm_table_at(sf, 2, 1), 171.6 * (1e-3 / 3.6e6));

    /* the ship owns each table once */
    int n = 0;
    for (int i = 0; i < 6; i++)
        n += s->owned_tables[i] != NULL;
    cr_assert_eq(n, 4);
    zm_ship_destroy(s);
}

Test(ship_file, condition_overrides_defaults)
{
    zm_ship *s;
    zm_error e;
    cr_assert_eq(zm_ship_load(FIX "valid.ship", &s, NULL, &e), ZM_OK, "%s", e.msg);
    const zm_condition *l = &s->cond[0], *b = &s->cond[1];
    /* ballast overrides ... */
    assert_near(b->hull.draught_fore_m, 6.0);
    assert_near(b->hull.draught_aft_m, 8.6);
    assert_near(b->hull.displacement_m3, 26300.0);
    assert_near(b->hull.gm_m, 6.5);
    assert_near(b->windage.frontal_area_m2, 1000.0);
    assert_near(b->windage.lateral_area_m2, 3500.0);
    cr_assert_eq(b->windage.blendermann_type, 2);
    /* ... and inherits the rest */
    assert_near(b->hull.lpp_m, 200.0);
    assert_near(b->hull.cm, 0.98);
    assert_near(b->hull.half_entrance_rad, 12.08 * (M_PI / 180.0));
    assert_near(b->windage.superstructure_lateral_area_m2, 700.0);
    assert_near(b->windage.loa_m, 210.0);
    /* loaded has no overrides */
    cr_assert_eq(memcmp(&l->hull, &s->cond[0].hull, sizeof l->hull), 0);
    assert_near(l->hull.draught_aft_m, 10.0);
    assert_near(l->windage.frontal_area_m2, 800.0);
    zm_ship_destroy(s);
}

Test(ship_file, minimal_file_gets_defaults)
{
    zm_ship *s;
    zm_warnings w = {0};
    zm_error e;
    cr_assert_eq(zm_ship_load(FIX "valid-minimal.ship", &s, &w, &e), ZM_OK, "%s", e.msg);
    cr_assert_eq(w.count, 0, "unexpected warning: %s", w.text[0]);
    cr_assert_str_eq(s->type, "tanker", "type is matched case-insensitively");
    cr_assert_eq(s->resistance_method, ZM_RES_HOLTROP1984);
    cr_assert_null(s->resistance_curve);
    cr_assert_eq(s->waves.method, ZM_RAW_SNNM);
    cr_assert_eq(s->waves.spectrum, ZM_SPECTRUM_ITTC);
    cr_assert_eq(s->waves.spreading, ZM_SPREADING_COS2);
    assert_near(s->water.rho_kg_m3, 1025.0);
    assert_near(s->water.nu_m2_s, 1.18831e-6);
    assert_near(s->service_speed_mps, 14.5 * GSL_CONST_MKSA_KNOT);
    /* conditions in file order; the first is the default */
    cr_assert_eq(s->ncond, 2);
    cr_assert_str_eq(s->cond[0].name, "design");
    cr_assert_str_eq(s->cond[1].name, "scantling");
    cr_assert_eq(s->default_condition, 0);

    const zm_hull *h = &s->cond[0].hull; /* ships/README.md defaults */
    assert_near(h->draught_fore_m, 9.5);
    assert_near(h->bulb_area_m2, 0.0);
    assert_near(h->bulb_centre_m, 0.0);
    assert_near(h->transom_area_m2, 0.0);
    assert_unset(h->wetted_surface_m2);
    assert_unset(h->half_entrance_rad);
    assert_near(h->stern_coefficient, 0.0);
    assert_near(h->appendage_area_m2, 0.0);
    assert_near(h->appendage_k2, 1.5);
    assert_near(h->roughness_m, 150e-6);
    assert_unset(h->entrance_length_m);
    assert_unset(h->run_length_m);
    assert_near(h->kyy, 0.25);
    assert_near(h->kxx, 0.38);
    assert_unset(h->gm_m);
    cr_assert_eq(h->screws, 1);
    assert_unset(s->cond[0].freeboard_fp_m);
    assert_near(s->cond[1].hull.displacement_m3, 48000.0);

    const zm_windage *wd = &s->cond[0].windage;
    assert_near(wd->lateral_centroid_x_m, 0.0);
    cr_assert_eq(wd->blendermann_type, 15, "Blendermann row 15, tanker loaded, from type");
    assert_near(wd->wind_height_m, 10.0);
    cr_assert_null(wd->coefficients);

    assert_near(s->propeller.x_m, -0.48 * 174);
    assert_near(s->propeller.shaft_height_m, 0.55 * 6.2);
    cr_assert_null(s->propeller.kt_kq);
    assert_unset(s->interaction.wake);
    assert_unset(s->interaction.thrust_deduction);
    assert_unset(s->interaction.eta_r);
    assert_unset(s->rudder.x_m); /* manoeuvring.h: ZM_UNSET = -0.5 Lpp */
    assert_near(s->rudder.max_angle_rad, 35 * (M_PI / 180.0));
    assert_unset(s->rudder.t_r);
    assert_unset(s->rudder.a_h);
    assert_unset(s->rudder.x_h_ratio);
    assert_unset(s->rudder.gamma_r);
    assert_unset(s->rudder.epsilon);
    assert_unset(s->rudder.kappa);
    assert_unset(s->rudder.l_r_ratio);
    assert_unset(s->derivatives.xvv);
    assert_unset(s->derivatives.xvvvv);
    assert_unset(s->derivatives.yv);
    assert_unset(s->derivatives.yvvv);
    assert_unset(s->derivatives.nv);
    assert_unset(s->derivatives.nvvv);

    const zm_engine *en = &s->engine;
    assert_near(en->mcr_power_w, 9000e3);
    assert_near(en->mcr_rev_s, 127.0 / 60.0);
    assert_near(en->gear_ratio, 1.0);
    assert_near(en->shaft_efficiency, 0.99);
    assert_near(en->service_power_frac, 0.85);
    assert_near(en->max_rev_frac, 1.05);
    assert_near(en->overload_rev_frac, 1.07);
    assert_near(en->overload_power_frac, 1.10);
    assert_near(en->sfoc_base_kg_j, 175 * (1e-3 / 3.6e6));
    cr_assert_null(en->sfoc);
    assert_near(en->co2_per_fuel, 3.114);
    for (int i = 0; i < 6; i++)
        cr_assert_null(s->owned_tables[i]);
    zm_ship_destroy(s);
}

/* The same sections in reverse order give the same ship. */
Test(ship_file, section_order_does_not_matter)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    /* split at the section headers and write them backwards */
    const char *sec[16];
    int n = 0;
    for (const char *p = base; (p = strstr(p, "\n[")); p++)
        sec[n++] = p + 1;
    size_t len = strlen(base);
    char *rev = calloc(1, len + 2);
    for (int i = n - 1; i >= 0; i--) {
        const char *end = i + 1 < n ? sec[i + 1] : base + len;
        strncat(rev, sec[i], (size_t)(end - sec[i]));
    }
    zm_ship *a, *b;
    zm_error e;
    cr_assert_eq(zm_ship_load(FIX "valid.ship", &a, NULL, &e), ZM_OK, "%s", e.msg);
    zm_warnings w;
    cr_assert_eq(load_text(dir, "reversed.ship", rev, &b, &w, &e), ZM_OK, "%s", e.msg);
    /* conditions keep their file order: ballast came first now */
    cr_assert_str_eq(b->cond[0].name, "ballast");
    cr_assert_str_eq(b->cond[1].name, "loaded");
    int ia, ib;
    cr_assert_eq(zm_ship_find_condition(a, "ballast", &ia, NULL), ZM_OK);
    cr_assert_eq(zm_ship_find_condition(b, "ballast", &ib, NULL), ZM_OK);
    cr_assert_eq(b->default_condition, ib);
    for (int k = 0; k < 2; k++, ia = 1 - ia, ib = 1 - ib) {
        cr_assert_eq(memcmp(&a->cond[ia].hull, &b->cond[ib].hull, sizeof(zm_hull)), 0);
        cr_assert_eq(
            memcmp(&a->cond[ia].windage, &b->cond[ib].windage, offsetof(zm_windage, coefficients)),
            0);
    }
    cr_assert_eq(memcmp(&a->rudder, &b->rudder, sizeof(zm_rudder)), 0);
    cr_assert_eq(memcmp(&a->derivatives, &b->derivatives, sizeof(zm_hull_derivatives)), 0);
    cr_assert_eq(memcmp(&a->interaction, &b->interaction, sizeof(zm_interaction)), 0);
    assert_near(b->propeller.x_m, a->propeller.x_m);
    assert_near(b->engine.sfoc_base_kg_j, a->engine.sfoc_base_kg_j);
    assert_near(zm_table_at(b->engine.sfoc, 3, 1), zm_table_at(a->engine.sfoc, 3, 1));
    zm_ship_destroy(a);
    zm_ship_destroy(b);
    free(rev);
    free(base);
    remove_dir(dir);
}

Test(ship_file, find_condition)
{
    zm_ship *s;
    zm_error e;
    cr_assert_eq(zm_ship_load(FIX "valid.ship", &s, NULL, &e), ZM_OK, "%s", e.msg);
    int i = -1;
    cr_assert_eq(zm_ship_find_condition(s, NULL, &i, &e), ZM_OK);
    cr_assert_eq(i, 1, "NULL = the default condition (ballast)");
    cr_assert_eq(zm_ship_find_condition(s, "loaded", &i, &e), ZM_OK);
    cr_assert_eq(i, 0);
    cr_assert_eq(zm_ship_find_condition(s, "full", &i, &e), ZM_EINVAL);
    cr_assert(strstr(e.msg, "'full'"), "%s", e.msg);
    cr_assert(strstr(e.msg, "'loaded', 'ballast'"), "%s", e.msg);
    cr_assert_eq(zm_ship_find_condition(NULL, "loaded", &i, &e), ZM_EINVAL);
    zm_ship_destroy(s);
}

Test(ship_file, destroy_null_and_bad_arguments)
{
    zm_ship_destroy(NULL);
    zm_ship *s = (zm_ship *)1;
    zm_error e;
    cr_assert_eq(zm_ship_load(NULL, &s, NULL, &e), ZM_EINVAL);
    cr_assert_null(s);
    cr_assert_eq(zm_ship_load(FIX "valid.ship", NULL, NULL, &e), ZM_EINVAL);
    cr_assert_eq(zm_ship_load(FIX "no-such.ship", &s, NULL, &e), ZM_EIO);
    cr_assert(strstr(e.msg, "no-such.ship: cannot open"), "%s", e.msg);
    /* err may be NULL */
    cr_assert_eq(zm_ship_load(FIX "bad-syntax.ship", &s, NULL, NULL), ZM_EPARSE);
}

/* ------------------------------------------------------ parse errors */

static void expect_fixture_error(const char *name, int code, const char *where, const char *what)
{
    char path[512];
    snprintf(path, sizeof path, FIX "%s", name);
    zm_ship *s = (zm_ship *)1;
    zm_error e = {0};
    int rc = zm_ship_load(path, &s, NULL, &e);
    cr_assert_eq(rc, code, "%s: rc %d: %s", name, rc, e.msg);
    cr_assert_eq(e.code, code);
    cr_assert_null(s);
    cr_assert(strstr(e.msg, where), "'%s' not in '%s'", where, e.msg);
    cr_assert(strstr(e.msg, what), "'%s' not in '%s'", what, e.msg);
}

Test(ship_file, parse_errors_name_file_line_and_key)
{
    expect_fixture_error("bad-unknown-section.ship", ZM_EPARSE, "bad-unknown-section.ship:3: [hul]",
                         "unknown section (did you mean '[hull]'?)");
    expect_fixture_error(
        "bad-unknown-key.ship", ZM_EPARSE,
        "bad-unknown-key.ship:4: [hull] draugth_aft_m:", "did you mean 'draught_aft_m'?");
    expect_fixture_error(
        "bad-duplicate-key.ship", ZM_EPARSE,
        "bad-duplicate-key.ship:5: [hull] beam_m:", "duplicate key (first given on line 3)");
    expect_fixture_error("bad-nonnumeric.ship", ZM_EPARSE,
                         "bad-nonnumeric.ship:4: [hull] lpp_m:", "not a number (got '200 m')");
    expect_fixture_error("bad-syntax.ship", ZM_EPARSE, "bad-syntax.ship:3:",
                         "expected 'key = value' or '[section]' (got 'lpp_m 200')");
    expect_fixture_error("bad-key-outside.ship", ZM_EPARSE,
                         "bad-key-outside.ship:2: lpp_m:", "before the first [section]");
    expect_fixture_error(
        "bad-wrong-section.ship", ZM_EPARSE,
        "bad-wrong-section.ship:4: [rudder] diameter_m:", "it belongs in [propeller]");
    expect_fixture_error("bad-duplicate-section.ship", ZM_EPARSE,
                         "bad-duplicate-section.ship:4: [hull]",
                         "duplicate section (first on line 2)");
    expect_fixture_error(
        "bad-condition-key.ship", ZM_EPARSE,
        "bad-condition-key.ship:5: [condition loaded] mcr_rpm:", "it belongs in [engine]");
}

/* ------------------------------------------ errors in a complete file */

typedef struct mutation {
    const char *old, *new_; /* replace old by new_ in valid.ship ... */
    const char *cut_to;     /* ... or, if set, delete from old up to cut_to */
    int code;
    const char *at;   /* the message's line is that of this text in the mutated file */
    const char *what; /* "[section] key: ..." part of the message */
} mutation;

static const mutation MUTATIONS[] = {
    /* impossible values */
    {"lpp_m = 200 ", "lpp_m = -200 ", NULL, ZM_ERANGE, "lpp_m = -200",
     "[hull] lpp_m: must be positive (got -200) in condition 'loaded'"},
    {"cm = 0.98", "cm = 1.2", NULL, ZM_ERANGE, "cm = 1.2",
     "[hull] cm: must be in (0, 1] (got 1.2)"},
    {"cwp = 0.75", "cwp = 0", NULL, ZM_ERANGE, "cwp = 0", "[hull] cwp: must be in (0, 1]"},
    {"lwl_m = 205", "lwl_m = 250", NULL, ZM_ERANGE, "lwl_m = 250",
     "[hull] lwl_m: must lie within 0.8-1.2 lpp_m"},
    {"lwl_m = 205", "lwl_m = 155", NULL, ZM_ERANGE, "lwl_m = 155", "[hull] lwl_m: must lie within"},
    {"loa_m = 210", "loa_m = 190", NULL, ZM_ERANGE, "loa_m = 190", "[hull] loa_m: shorter than"},
    {"draught_aft_m = 8.6", "draught_aft_m = 33", NULL, ZM_ERANGE, "draught_aft_m = 33",
     "[condition ballast] draught_aft_m: exceeds beam_m (32 m) (got 33)"},
    {"draught_fore_m = 10 ", "draught_fore_m = 40 ", NULL, ZM_ERANGE, "draught_fore_m = 40",
     "[hull] draught_fore_m: exceeds beam_m (32 m) (got 40) in condition 'loaded'"},
    {"displacement_m3 = 37500", "displacement_m3 = 70000", NULL, ZM_ERANGE,
     "displacement_m3 = 70000", "[hull] displacement_m3: gives C_B = V/(Lwl B T) = 1.067, above 1"},
    {"cm = 0.98", "cm = 0.5", NULL, ZM_ERANGE, "displacement_m3 = 37500", "C_P = C_B/C_M"},
    {"screws = 1", "screws = 3", NULL, ZM_ERANGE, "screws = 3", "[hull] screws: must be 1 or 2"},
    {"screws = 1", "screws = 1.5", NULL, ZM_EPARSE, "screws = 1.5",
     "[hull] screws: not a whole number (got '1.5')"},
    {"blades = 4", "blades = 1", NULL, ZM_ERANGE, "blades = 1",
     "[propeller] blades: a propeller has at least 2 blades"},
    {"bulb_centre_m = 4 ", "bulb_centre_m = 12 ", NULL, ZM_ERANGE, "bulb_centre_m = 12",
     "[hull] bulb_centre_m: must lie between the keel and draught_fore_m"},
    {"superstructure_lateral_area_m2 = 700", "superstructure_lateral_area_m2 = 2700", NULL,
     ZM_ERANGE, "superstructure_lateral_area_m2 = 2700",
     "[superstructure] superstructure_lateral_area_m2: exceeds lateral_area_m2"},
    {"lateral_centroid_height_m = 9.5", "lateral_centroid_height_m = 31", NULL, ZM_ERANGE,
     "lateral_centroid_height_m = 31", "must lie below bridge_height_m"},
    {"blendermann_type = 2", "blendermann_type = 18", NULL, ZM_ERANGE, "blendermann_type = 18",
     "[condition ballast] blendermann_type: must be in [1, 17]"},
    {"stern_coefficient = 10", "stern_coefficient = 30", NULL, ZM_ERANGE, "stern_coefficient = 30",
     "[hull] stern_coefficient: must be in [-25, 10]"},
    {"kyy = 0.26", "kyy = 0", NULL, ZM_ERANGE, "kyy = 0", "[hull] kyy: must be in (0, 0.6)"},
    {"max_angle_deg = 35", "max_angle_deg = 95", NULL, ZM_ERANGE, "max_angle_deg = 95",
     "[rudder] max_angle_deg: must be in (0, 90)"},
    {"x_m = -99", "x_m = 20", NULL, ZM_ERANGE, "x_m = 20", "[rudder] x_m: must lie abaft midship"},
    {"wake_fraction = 0.25", "wake_fraction = 1.0", NULL, ZM_ERANGE, "wake_fraction = 1.0",
     "[propeller] wake_fraction: must be in (-1, 1)"},
    {"service_power_pct = 85", "service_power_pct = 120", NULL, ZM_ERANGE,
     "service_power_pct = 120", "[engine] service_power_pct: must be in (0, 100]"},
    {"overload_rpm_pct = 107", "overload_rpm_pct = 100", NULL, ZM_ERANGE, "overload_rpm_pct = 100",
     "[engine] overload_rpm_pct: below max_rpm_pct (105)"},
    {"overload_rpm_pct = 107", "overload_rpm_pct = 107\ntorque_corner_rpm_pct = 101", NULL,
     ZM_ERANGE, "torque_corner_rpm_pct = 101",
     "[engine] torque_corner_rpm_pct: must be in (0, 100] (got 101)"},
    {"overload_rpm_pct = 107", "overload_rpm_pct = 107\noverload_mep_pct = 95", NULL, ZM_ERANGE,
     "overload_mep_pct = 95", "[engine] overload_mep_pct: must be at least 100 (got 95)"},
    {"overload_rpm_pct = 107", "overload_rpm_pct = 107\nmin_rpm_pct = 100", NULL, ZM_ERANGE,
     "min_rpm_pct = 100", "[engine] min_rpm_pct: must be in [0, 100) (got 100)"},
    {"mcr_rpm = 105", "mcr_rpm = 0", NULL, ZM_ERANGE, "mcr_rpm = 0",
     "[engine] mcr_rpm: must be positive (got 0)"},
    {"water_density_kg_m3 = 1026.0", "water_density_kg_m3 = -1", NULL, ZM_ERANGE,
     "water_density_kg_m3 = -1", "[ship] water_density_kg_m3: must be positive"},
    /* not plain decimals, and magnitudes no ship has (issue 14) */
    {"blades = 4", "blades = 0x4", NULL, ZM_EPARSE, "blades = 0x4",
     "[propeller] blades: not a number (got '0x4'); ship files take plain decimal numbers"},
    {"lpp_m = 200 ", "lpp_m = 0x19 ", NULL, ZM_EPARSE, "lpp_m = 0x19",
     "[hull] lpp_m: not a number (got '0x19')"},
    {"cm = 0.98", "cm = infinity", NULL, ZM_EPARSE, "cm = infinity",
     "[hull] cm: not a number (got 'infinity')"},
    {"cm = 0.98", "cm = 1e999", NULL, ZM_EPARSE, "cm = 1e999", "[hull] cm: not a number"},
    {"beam_m = 32", "beam_m = 1e308", NULL, ZM_ERANGE, "beam_m = 1e308",
     "[hull] beam_m: implausible value: beyond 150 m (the widest ship built is 124 m) "
     "(got 1e308)"},
    {"lpp_m = 200 ", "lpp_m = 200000 ", NULL, ZM_ERANGE, "lpp_m = 200000",
     "[hull] lpp_m: implausible value: beyond 500 m"},
    {"mcr_power_kw = 32000", "mcr_power_kw = 32000000", NULL, ZM_ERANGE,
     "mcr_power_kw = 32000000", "[engine] mcr_power_kw: implausible value: beyond 200000 kW"},
    {"sfoc_base_g_kwh = 171", "sfoc_base_g_kwh = 17.1", NULL, ZM_ERANGE,
     "sfoc_base_g_kwh = 17.1", "[engine] sfoc_base_g_kwh: implausible value: outside 72-1000"},
    {"kyy = 0.26", "kyy = 2.6e7", NULL, ZM_ERANGE, "kyy = 2.6e7",
     "[hull] kyy: implausible value: beyond 1e+06 (no number of a ship file"},
    /* keys and values that are wrong */
    {"default_condition = ballast", "default_condition = full", NULL, ZM_EPARSE,
     "default_condition = full",
     "[ship] default_condition: no [condition full] (conditions: loaded, ballast)"},
    {"type = general cargo", "type = submarine", NULL, ZM_EPARSE, "type = submarine",
     "[ship] type: unknown value, expected one of 'bulk carrier'"},
    {"spectrum = jonswap", "spectrum = pm", NULL, ZM_EPARSE, "spectrum = pm",
     "[ship] spectrum: unknown value, expected one of 'ittc', 'jonswap' (got pm)"},
    {"[hull]", "[Hull]", NULL, ZM_EPARSE, "[Hull]",
     "[Hull]: unknown section (did you mean '[hull]'?)"},
    {"lpp_m = 200 ", "lpp = 200 ", NULL, ZM_EPARSE, "lpp = 200",
     "[hull] lpp: unknown key (did you mean 'lpp_m'?)"},
    {"mcr_power_kw = 32000", "mcr_power = 32000", NULL, ZM_EPARSE, "mcr_power = 32000",
     "[engine] mcr_power: unknown key (did you mean 'mcr_power_kw'?)"},
    {"cwp = 0.75", "cb = 0.57", NULL, ZM_EPARSE, "cb = 0.57",
     "[hull] cb: unknown key (C_B is not an input"},
    {"[condition ballast]", "[condition loaded]", NULL, ZM_EPARSE,
     "[condition loaded]\ndraught_fore_m = 6.0",
     "[condition loaded]: duplicate section (first on line"},
    {"[condition ballast]", "[condition]", NULL, ZM_EPARSE, "[condition]\n",
     "[condition]: a loading condition needs a name"},
    {"[condition ballast]", "[conditoin ballast]", NULL, ZM_EPARSE, "[conditoin ballast]",
     "did you mean '[condition ballast]'?"},
    {"[rudder]", "[rudder", NULL, ZM_EPARSE, "[rudder\n", "malformed section header"},
    /* missing keys and sections */
    {"lpp_m = 200 ", "", NULL, ZM_EPARSE, "[condition loaded]",
     "[condition loaded] lpp_m: required key missing (give it in [hull] or in [condition loaded])"},
    {"name = HM1982 example", "", NULL, ZM_EPARSE, "[ship]", "[ship] name: required key missing"},
    {"bulb_centre_m = 4 ", "", NULL, ZM_EPARSE, "bulb_area_m2 = 20",
     "[hull] bulb_centre_m: required key missing (bulb_area_m2 > 0)"},
    {"resistance_curve = valid-resistance.csv", "", NULL, ZM_EPARSE, "resistance_method = table",
     "[ship] resistance_curve: required key missing (resistance_method = table)"},
    {"sfoc_base_g_kwh = 171", "sfoc_base_g_kwh = 171\n[x]", NULL, ZM_EPARSE, "[x]",
     "[x]: unknown section"},
    /* (a file without [rudder] loads: test_ship_parts.c) */
    {"[condition loaded]", NULL, "[propeller]", ZM_EPARSE, NULL,
     "[condition]: no loading condition"},
    /* tables */
    {"resistance_curve = valid-resistance.csv", "resistance_curve = nosuch.csv", NULL, ZM_EIO,
     "resistance_curve = nosuch.csv", "[ship] resistance_curve: cannot use table: "},
    {"kt_kq_table = valid-ktkq.csv", "kt_kq_table = table-bad-order.csv", NULL, ZM_EPARSE,
     "kt_kq_table = table-bad-order.csv", "[propeller] kt_kq_table: cannot use table: "},
    {"wind_coefficients = valid-wind.csv", "wind_coefficients = valid-ktkq.csv", NULL, ZM_EPARSE,
     "wind_coefficients = valid-ktkq.csv", "column 'angle_deg': missing from the header"},
};

Test(ship_file, errors_in_a_complete_file)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    for (size_t i = 0; i < sizeof MUTATIONS / sizeof MUTATIONS[0]; i++) {
        const mutation *m = &MUTATIONS[i];
        char *text = m->cut_to ? cut(base, m->old, m->cut_to) : replace(base, m->old, m->new_);
        char name[32], where[64];
        snprintf(name, sizeof name, "m%02zu.ship", i);
        snprintf(where, sizeof where, "%s:%d: ", name, m->at ? line_of(text, m->at) : 0);
        zm_ship *s = (zm_ship *)1;
        zm_warnings w;
        zm_error e;
        int rc = load_text(dir, name, text, &s, &w, &e);
        cr_expect_eq(rc, m->code, "%s (%s): rc %d: %s", name, m->new_ ? m->new_ : m->old, rc,
                     e.msg);
        cr_expect_eq(e.code, rc);
        cr_expect_null(s);
        cr_expect(strstr(e.msg, where), "%s: '%s' not in '%s'", name, where, e.msg);
        cr_expect(strstr(e.msg, m->what), "%s: '%s' not in '%s'", name, m->what, e.msg);
        free(text);
    }
    free(base);
    remove_dir(dir);
}

/* Errors in a table name the table file and its line. */
Test(ship_file, table_errors_name_the_table_line)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    zm_ship *s;
    zm_warnings w;
    zm_error e;
    char *t = replace(base, "kt_kq_table = valid-ktkq.csv", "kt_kq_table = table-bad-order.csv");
    cr_assert_eq(load_text(dir, "t.ship", t, &s, &w, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "/table-bad-order.csv:5: column 'j': values must increase"), "%s",
              e.msg);
    free(t);

    char path[128];
    snprintf(path, sizeof path, "%s/neg.csv", dir);
    write_text(path, "speed_kn,resistance_kn\n10,200\n12,-5\n");
    t = replace(base, "resistance_curve = valid-resistance.csv", "resistance_curve = neg.csv");
    cr_assert_eq(load_text(dir, "t.ship", t, &s, &w, &e), ZM_ERANGE);
    cr_assert(strstr(e.msg, "neg.csv: data row 2: speed and resistance must not be negative"), "%s",
              e.msg);
    free(t);

    snprintf(path, sizeof path, "%s/half.csv", dir);
    write_text(path, "angle_deg,cx,cy,cn\n0,-0.5,0,0\n90,0,0.8,0\n");
    t = replace(base, "wind_coefficients = valid-wind.csv", "wind_coefficients = half.csv");
    cr_assert_eq(load_text(dir, "t.ship", t, &s, &w, &e), ZM_ERANGE);
    cr_assert(strstr(e.msg, "angle_deg must cover 0 to 180 (got 0 to 90)"), "%s", e.msg);
    free(t);
    free(base);
    remove_dir(dir);
}

Test(ship_file, too_many_conditions_and_long_lines)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    zm_ship *s;
    zm_warnings w;
    zm_error e;
    char extra[512] = "";
    for (int i = 0; i < ZM_MAX_CONDITIONS - 1; i++)
        snprintf(extra + strlen(extra), sizeof extra - strlen(extra), "[condition c%d]\n", i);
    strcat(extra, "[condition loaded]");
    char *t = replace(base, "[condition loaded]", extra);
    cr_assert_eq(load_text(dir, "many.ship", t, &s, &w, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "more than 8 loading conditions"), "%s", e.msg);
    free(t);

    char longline[400] = "name = ";
    memset(longline + 7, 'x', 250);
    longline[257] = '\0';
    t = replace(base, "name = HM1982 example", longline);
    cr_assert_eq(load_text(dir, "long.ship", t, &s, &w, &e), ZM_EPARSE);
    char where[64];
    snprintf(where, sizeof where, "long.ship:%d: line longer than", line_of(t, "name = x"));
    cr_assert(strstr(e.msg, where), "%s", e.msg);
    free(t);
    /* a long comment is fine: comments are removed first */
    char longcomment[400] = "name = HM1982 example  # ";
    memset(longcomment + 25, 'c', 300);
    longcomment[325] = '\0';
    t = replace(base, "name = HM1982 example", longcomment);
    cr_assert_eq(load_text(dir, "comment.ship", t, &s, &w, &e), ZM_OK, "%s", e.msg);
    cr_assert_str_eq(s->name, "HM1982 example");
    zm_ship_destroy(s);
    free(t);
    free(base);
    remove_dir(dir);
}

/* SFOC_base from the curve alone: the curve's minimum is the GHG-3 curve's
 * minimum 1.28 - 0.71^2/(4 0.455) times SFOC_base (Jalkanen et al. 2012). */
Test(ship_file, sfoc_base_from_curve)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    char *t = replace(base, "sfoc_base_g_kwh = 171", "");
    zm_ship *s;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(load_text(dir, "t.ship", t, &s, &w, &e), ZM_OK, "%s", e.msg);
    double want = 171.6 / (1.28 - 0.71 * 0.71 / (4 * 0.455)) * (1e-3 / 3.6e6);
    cr_assert_float_eq(s->engine.sfoc_base_kg_j, want, 1e-14 * want, "same arithmetic, rounding");
    zm_ship_destroy(s);
    free(t);
    t = cut(base, "sfoc_base_g_kwh = 171", "co2_factor");
    cr_assert_eq(load_text(dir, "t2.ship", t, &s, &w, &e), ZM_EPARSE);
    cr_assert(strstr(e.msg, "[engine] sfoc_base_g_kwh: required key missing"), "%s", e.msg);
    free(t);
    free(base);
    remove_dir(dir);
}

/* -------------------------------------------------------- warnings */

static int has_warning(const zm_warnings *w, const char *a, const char *b)
{
    for (int i = 0; i < w->count; i++)
        if (strstr(w->text[i], a) && strstr(w->text[i], b))
            return 1;
    return 0;
}

Test(ship_file, implausible_values_warn)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    static const struct {
        const char *old, *new_, *key, *what, *at; /* at: line of the warning, NULL = new_ */
    } cases[] = {
        /* C_B = 20000/(205 32 10) = 0.305 */
        {"displacement_m3 = 37500", "displacement_m3 = 20000", "[hull] displacement_m3",
         "C_B = V/(Lwl B T) = 0.305 is outside the usual 0.35-0.90", NULL},
        {"gm_m = 2.5", "gm_m = -0.5", "[hull] gm_m", "seakeeping will refuse", NULL},
        /* L/B = 200/20 = 10 */
        {"beam_m = 32", "beam_m = 20", "[hull] beam_m", "L/B = 10.00 is outside the usual 4-9",
         NULL},
        /* tip 6 + 4 = 10 m above the keel, ballast T_A = 8.6 m */
        {"shaft_height_m = 4.4", "shaft_height_m = 6", "[propeller] shaft_height_m",
         "propeller tip above the waterline at rest in condition 'ballast'", NULL},
        {"resistance_method = table", "resistance_method = holtrop1982", "[ship] resistance_curve",
         "not used", "resistance_curve ="},
        {"sfoc_base_g_kwh = 171", "sfoc_base_g_kwh = 300", "[engine] sfoc_base_g_kwh", "150-250",
         NULL},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *t = replace(base, cases[i].old, cases[i].new_);
        zm_ship *s;
        zm_warnings w;
        zm_error e;
        cr_assert_eq(load_text(dir, "w.ship", t, &s, &w, &e), ZM_OK, "%s: %s", cases[i].new_,
                     e.msg);
        char where[64];
        snprintf(where, sizeof where,
                 "w.ship:%d: %s:", line_of(t, cases[i].at ? cases[i].at : cases[i].new_),
                 cases[i].key);
        cr_expect(has_warning(&w, where, cases[i].what), "%s: no warning '%s ... %s' (%d: %s)",
                  cases[i].new_, where, cases[i].what, w.count, w.count ? w.text[0] : "");
        zm_ship_destroy(s);
        free(t);
    }
    free(base);
    remove_dir(dir);
}

/* ------------------------------------------------------------ fuzz */

static uint64_t rng_state = 0x2545F4914F6CDD1DULL;
static uint32_t rnd(uint32_t n) /* xorshift64*, Vigna 2016 */
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (uint32_t)((rng_state * 0x2545F4914F6CDD1DULL) >> 33) % n;
}

/* One random edit of s (length *n, capacity cap). */
static void mutate(char *s, size_t *n, size_t cap)
{
    static const char alphabet[] = "[]=#;:.-+eE0123456789 \t\nabcxyz_\"\\";
    static const char *const lines[] = {"[condition x]\n",
                                        "lpp_m = -1\n",
                                        "= =\n",
                                        "[\n",
                                        "screws = 2\n",
                                        "[hull]\n",
                                        "draught_aft_m = 1e308\n",
                                        "cm = nan\n",
                                        "blades = 99999999\n",
                                        "[condition loaded]\n",
                                        "wind_coefficients = /dev/null\n",
                                        "sfoc_curve = valid-ktkq.csv\n",
                                        "x_m = inf\n",
                                        "default_condition =\n",
                                        "\xEF\xBB\xBF\n",
                                        "lcb_pct = -49.99\n"};
    if (*n == 0)
        return;
    size_t at = rnd((uint32_t)*n);
    switch (rnd(5)) {
    case 0: /* change a byte */
        s[at] = rnd(4) ? alphabet[rnd(sizeof alphabet - 1)] : (char)(1 + rnd(255));
        break;
    case 1: { /* delete up to 8 bytes */
        size_t k = 1 + rnd(8);
        if (at + k > *n)
            k = *n - at;
        memmove(s + at, s + at + k, *n - at - k + 1);
        *n -= k;
        break;
    }
    case 2: { /* insert a line from the pool at a line start */
        while (at > 0 && s[at - 1] != '\n')
            at--;
        const char *l = lines[rnd(sizeof lines / sizeof lines[0])];
        size_t k = strlen(l);
        if (*n + k + 1 > cap)
            return;
        memmove(s + at + k, s + at, *n - at + 1);
        memcpy(s + at, l, k);
        *n += k;
        break;
    }
    case 3: { /* delete a line */
        while (at > 0 && s[at - 1] != '\n')
            at--;
        const char *e = strchr(s + at, '\n');
        size_t k = e ? (size_t)(e - (s + at)) + 1 : *n - at;
        memmove(s + at, s + at + k, *n - at - k + 1);
        *n -= k;
        break;
    }
    default: { /* duplicate a line */
        while (at > 0 && s[at - 1] != '\n')
            at--;
        const char *e = strchr(s + at, '\n');
        size_t k = e ? (size_t)(e - (s + at)) + 1 : *n - at;
        if (*n + k + 1 > cap)
            return;
        memmove(s + at + k, s + at, *n - at + 1);
        *n += k;
        break;
    }
    }
}

Test(ship_file, fuzz_never_crashes)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    size_t blen = strlen(base), cap = blen + 4096;
    char *buf = malloc(cap);
    int ok = 0;
    for (int i = 0; i < 200; i++) {
        memcpy(buf, base, blen + 1);
        size_t n = blen;
        int edits = 1 + (int)rnd(4);
        for (int k = 0; k < edits; k++)
            mutate(buf, &n, cap);
        char name[32], path[128];
        snprintf(name, sizeof name, "fuzz-%03d.ship", i);
        snprintf(path, sizeof path, "%s/%s", dir, name);
        zm_ship *s = (zm_ship *)1;
        zm_warnings w;
        zm_error e;
        int rc = load_text(dir, name, buf, &s, &w, &e);
        if (rc == ZM_OK) {
            cr_assert_not_null(s);
            cr_assert(s->ncond >= 1 && s->ncond <= ZM_MAX_CONDITIONS);
            cr_assert(s->default_condition >= 0 && s->default_condition < s->ncond);
            for (int c = 0; c < s->ncond; c++)
                cr_assert(s->cond[c].hull.lpp_m > 0 && isfinite(s->cond[c].hull.displacement_m3));
            zm_ship_destroy(s);
            ok++;
        } else {
            cr_assert(rc == ZM_EPARSE || rc == ZM_ERANGE || rc == ZM_EIO, "%s: rc %d: %s", name, rc,
                      e.msg);
            cr_assert_eq(e.code, rc);
            cr_assert_null(s);
            cr_assert(e.msg[0] != '\0', "%s: empty message", name);
            cr_assert(strncmp(e.msg, path, strlen(path)) == 0,
                      "%s: message does not start with the file: %s", name, e.msg);
        }
    }
    /* some mutations (in comments, say) leave a valid file */
    cr_assert(ok > 0 && ok < 200, "ok = %d", ok);
    free(buf);
    free(base);
    remove_dir(dir);
}

/* ------------------------------------------------- [seakeeping] keys */

/* [seakeeping] values in SI (g -> 9.81 m/s^2, deg -> rad), absent keys
 * ZM_UNSET, and its errors naming file, line and key. */
Test(ship_file, seakeeping_section)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    zm_ship *s;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(load_text(dir, "plain.ship", base, &s, &w, &e), ZM_OK, "%s", e.msg);
    assert_unset(s->seakeeping.wheelhouse_x_m);
    assert_unset(s->seakeeping.roll_period_s);
    cr_assert_eq(s->seakeeping.criteria_set, 0);
    for (int i = 0; i < ZM_SK_NCRIT; i++) {
        assert_unset(s->seakeeping.warning[i]);
        assert_unset(s->seakeeping.limit[i]);
    }
    zm_ship_destroy(s);

    const char *sec = "\n[seakeeping]\nwheelhouse_x_m = -61.5\nwheelhouse_height_m = 21.5\n"
                      "slamming_x_m = 55\nroll_period_s = 17.25\nroll_damping_viscous = 0.07\n"
                      "criteria = naval\nacc_vert_fp_warning_g = 0.2\nacc_vert_fp_limit_g = 0.25\n"
                      "roll_limit_deg = 5\npropeller_emergence_limit = 0.1\n";
    size_t n = strlen(base) + strlen(sec) + 1;
    char *text = malloc(n);
    snprintf(text, n, "%s%s", base, sec);
    cr_assert_eq(load_text(dir, "sk.ship", text, &s, &w, &e), ZM_OK, "%s", e.msg);
    const zm_seakeeping_data *d = &s->seakeeping;
    assert_near(d->wheelhouse_x_m, -61.5);
    assert_near(d->wheelhouse_height_m, 21.5);
    assert_near(d->slamming_x_m, 55.0);
    assert_near(d->roll_period_s, 17.25);
    assert_near(d->roll_damping_viscous, 0.07);
    cr_assert_eq(d->criteria_set, 1);
    assert_near(d->warning[0], 0.2 * 9.81);
    assert_near(d->limit[0], 0.25 * 9.81);
    assert_unset(d->warning[3]);
    assert_near(d->limit[3], 5 * M_PI / 180);
    assert_near(d->limit[6], 0.1);
    zm_ship_destroy(s);
    free(text);

    static const struct {
        const char *sec, *key, *what;
        int code;
    } bad[] = {
        {"\n[seakeeping]\nacc_vert_fp_warning_g = 0.3\nacc_vert_fp_limit_g = 0.25\n",
         "acc_vert_fp_warning_g", "must not exceed", ZM_ERANGE},
        {"\n[seakeeping]\nroll_warning_deg = 3\n", "roll_warning_deg", "needs its limit",
         ZM_EPARSE},
        {"\n[seakeeping]\ncriteria = pleasure\n", "criteria", "merchant", ZM_EPARSE},
        {"\n[seakeeping]\ndeck_wetness_limit = 1.5\n", "deck_wetness_limit", "must be in",
         ZM_ERANGE},
        {"\n[seakeeping]\nroll_period_s = -3\n", "roll_period_s", "positive", ZM_ERANGE},
        {"\n[seakeeping]\nwheelhouse_x_m = 900\n", "wheelhouse_x_m", "within the hull",
         ZM_ERANGE},
        {"\n[seakeeping]\nrao_table = none.csv\n", "rao_table", "cannot open", ZM_EIO},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        n = strlen(base) + strlen(bad[i].sec) + 1;
        text = malloc(n);
        snprintf(text, n, "%s%s", base, bad[i].sec);
        s = (zm_ship *)1;
        int rc = load_text(dir, "bad.ship", text, &s, &w, &e);
        cr_expect_eq(rc, bad[i].code, "%s: rc %d: %s", bad[i].key, rc, e.msg);
        cr_expect_null(s);
        cr_expect(strstr(e.msg, "bad.ship:") && strstr(e.msg, "[seakeeping]") &&
                      strstr(e.msg, bad[i].key) && strstr(e.msg, bad[i].what),
                  "%s", e.msg);
        free(text);
    }
    /* a valid RAO table, named relative to the ship file */
    char rao[128];
    snprintf(rao, sizeof rao, "%s/rao.csv", dir);
    write_text(rao, "omega_rad_s,heading_deg,heave_m_m,heave_phase_deg,pitch_deg_m,"
                    "pitch_phase_deg,roll_deg_m\n0.4,0,1,0,1,90,0\n0.8,0,0.5,-20,0.8,70,0\n"
                    "0.4,180,1,0,1,-90,0\n0.8,180,0.9,5,0.2,-80,0\n");
    const char *rsec = "\n[seakeeping]\nrao_table = rao.csv\n";
    n = strlen(base) + strlen(rsec) + 1;
    text = malloc(n);
    snprintf(text, n, "%s%s", base, rsec);
    cr_assert_eq(load_text(dir, "rao.ship", text, &s, &w, &e), ZM_OK, "%s", e.msg);
    cr_assert_str_eq(s->seakeeping.rao_table_path, rao);
    zm_ship_destroy(s);
    free(text);
    free(base);
    remove_dir(dir);
}

/* [corrections]: factors default to 1, are read as given, and are checked
 * against (0.2, 5) with a warning outside 0.7-2 (ships/README.md). */
Test(ship_file, corrections_section)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    zm_ship *s;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(load_text(dir, "t.ship", base, &s, &w, &e), ZM_OK, "%s", e.msg);
    cr_assert_eq(s->corrections.calm_resistance, 1.0);
    zm_ship_destroy(s);
    size_t n = strlen(base);
    const char *add = "\n[corrections]\ncalm_resistance_factor = 1.15\nwind_factor = 0.9\n"
                      "wave_factor = 2.5\n";
    char *t = malloc(n + strlen(add) + 1);
    memcpy(t, base, n);
    strcpy(t + n, add);
    cr_assert_eq(load_text(dir, "t.ship", t, &s, &w, &e), ZM_OK, "%s", e.msg);
    cr_assert_eq(s->corrections.calm_resistance, 1.15);
    cr_assert_eq(s->corrections.wind, 0.9);
    cr_assert_eq(s->corrections.waves, 2.5);
    cr_assert_eq(w.count, 1);
    cr_assert(strstr(w.text[0], "wave_factor"), "%s", w.text[0]);
    zm_ship_destroy(s);
    char *bad = replace(t, "wind_factor = 0.9", "wind_factor = 0.1");
    cr_assert_eq(load_text(dir, "t.ship", bad, &s, &w, &e), ZM_ERANGE);
    cr_assert(strstr(e.msg, "[corrections] wind_factor: must be in (0.2, 5)"), "%s", e.msg);
    free(bad);
    free(t);
    free(base);
    remove_dir(dir);
}

/* The load diagram's break points (engine.h): defaults when absent, the
 * file's values when given, and the engine's limits follow them. MAN B&W
 * project guides 2.04 draw line 4 as P ~ n^2 through the corner of line 5
 * (P ~ n through A): at engine speed x (fraction of SMCR speed) below the
 * corner r, the torque limit is x^2/r of P_A, which is what is checked. */
Test(ship_file, load_diagram_break_points)
{
    char dir[64];
    make_dir(dir);
    char *base = read_text(FIX "valid.ship");
    zm_ship *s;
    zm_warnings w;
    zm_error e;
    cr_assert_eq(load_text(dir, "t.ship", base, &s, &w, &e), ZM_OK, "%s", e.msg);
    cr_assert_float_eq(s->engine.torque_corner_rev_frac, 0.95, 1e-12);
    cr_assert_float_eq(s->engine.overload_mep_frac, s->engine.overload_power_frac, 1e-12);
    cr_assert_eq(s->engine.min_rev_frac, 0.0);
    zm_ship_destroy(s);
    char *t = replace(base, "overload_rpm_pct = 107",
                      "overload_rpm_pct = 107\ntorque_corner_rpm_pct = 88.5\n"
                      "overload_mep_pct = 104.5\nmin_rpm_pct = 31.5");
    cr_assert_eq(load_text(dir, "t.ship", t, &s, &w, &e), ZM_OK, "%s", e.msg);
    const zm_engine *en = &s->engine;
    cr_assert_float_eq(en->torque_corner_rev_frac, 0.885, 1e-12);
    cr_assert_float_eq(en->overload_mep_frac, 1.045, 1e-12);
    cr_assert_float_eq(en->min_rev_frac, 0.315, 1e-12);
    double x = 0.7385, n = x * en->mcr_rev_s;
    zm_engine_limit lim;
    double p = zm_engine_max_power(en, n, 0, &lim);
    cr_assert_eq(lim, ZM_LIMIT_TORQUE);
    cr_assert_float_eq(p, en->mcr_power_w * x * x / 0.885, 1e-9 * en->mcr_power_w);
    /* line 8's constant-mep part above the corner: P = 1.045 x P_A */
    x = 0.9731;
    p = zm_engine_max_power(en, x * en->mcr_rev_s, 1, &lim);
    cr_assert_eq(lim, ZM_LIMIT_TORQUE);
    cr_assert_float_eq(p, en->mcr_power_w * 1.045 * x, 1e-9 * en->mcr_power_w);
    zm_ship_destroy(s);
    free(t);
    free(base);
    remove_dir(dir);
}
