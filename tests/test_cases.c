/* One driver for reference cases kept as data (after PROJ's .gie files):
 * the files in tests/cases/ (NAME.case) name a method, its inputs and the
 * values it must give, each with its tolerance and source; this file reads
 * them and checks.
 * The format is described at the top of each case file.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "zermelo/propeller.h"
#include "zermelo/resistance.h"

#define CASES ZM_SOURCE_DIR "/tests/cases/"
#define KNOT_MPS (1852.0 / 3600.0)

typedef struct field {
    const char *name;
    size_t offset;
} field;

#define HULL(f)                                                                                    \
    {                                                                                              \
#f, offsetof(zm_hull, f)                                                                   \
    }
static const field HULL_FIELDS[] = {HULL(lpp_m),
                                    HULL(lwl_m),
                                    HULL(loa_m),
                                    HULL(beam_m),
                                    HULL(draught_fore_m),
                                    HULL(draught_aft_m),
                                    HULL(displacement_m3),
                                    HULL(lcb_pct),
                                    HULL(cm),
                                    HULL(cwp),
                                    HULL(bulb_area_m2),
                                    HULL(bulb_centre_m),
                                    HULL(transom_area_m2),
                                    HULL(wetted_surface_m2),
                                    HULL(half_entrance_rad),
                                    HULL(stern_coefficient),
                                    HULL(appendage_area_m2),
                                    HULL(appendage_k2),
                                    HULL(roughness_m),
                                    HULL(entrance_length_m),
                                    HULL(run_length_m),
                                    HULL(kyy),
                                    HULL(kxx),
                                    HULL(gm_m),
                                    {NULL, 0}};

#define PREP(f)                                                                                    \
    {                                                                                              \
#f, offsetof(zm_holtrop_hull, f)                                                           \
    }
static const field PREP_FIELDS[] = {
    PREP(cb),          PREP(cp),         PREP(S),   PREP(lr),           PREP(ie_deg),
    PREP(form_factor), PREP(c1),         PREP(c2),  PREP(c3),           PREP(c5),
    PREP(c7),          PREP(c12),        PREP(c13), PREP(c14),          PREP(c15),
    PREP(c16),         PREP(c17),        PREP(m1),  PREP(m3),           PREP(lambda),
    PREP(pb),          PREP(bulb_depth), PREP(ca),  PREP(ca_roughness), {NULL, 0}};

#define RES(f)                                                                                     \
    {                                                                                              \
#f, offsetof(zm_resistance, f)                                                             \
    }
static const field RES_FIELDS[] = {RES(froude),
                                   RES(reynolds),
                                   RES(form_factor),
                                   RES(cf),
                                   RES(ca),
                                   RES(friction_n),
                                   RES(appendages_n),
                                   RES(wave_n),
                                   RES(bulb_n),
                                   RES(transom_n),
                                   RES(correlation_n),
                                   RES(total_n),
                                   RES(effective_power_w),
                                   RES(wetted_surface_m2),
                                   RES(lr_m),
                                   RES(ie_deg),
                                   RES(c1),
                                   RES(c2),
                                   RES(c3),
                                   RES(c5),
                                   RES(c7),
                                   RES(c12),
                                   RES(c15),
                                   RES(c16),
                                   RES(m1),
                                   RES(m2),
                                   RES(lambda),
                                   RES(pb),
                                   RES(fni),
                                   RES(fnt),
                                   RES(c13),
                                   RES(c14),
                                   RES(c17),
                                   RES(m3),
                                   RES(m4),
                                   RES(ca_roughness),
                                   {NULL, 0}};

/* The double at `name` of one of the tables in struct base; NULL if none. */
static double *member(const field *t, void *base, const char *name)
{
    for (; t->name; t++)
        if (!strcmp(t->name, name))
            return (double *)(void *)((char *)base + t->offset);
    return NULL;
}

/* A hull of zeros with its optional inputs unset (Holtrop's estimates). */
static zm_hull blank_hull(void)
{
    zm_hull h;
    memset(&h, 0, sizeof h);
    h.wetted_surface_m2 = h.half_entrance_rad = h.roughness_m = ZM_UNSET;
    h.entrance_length_m = h.run_length_m = ZM_UNSET;
    return h;
}

typedef struct ref_case {
    char name[80], source[200];
    int line, have_prep, have_speed;
    zm_resistance_method method;
    zm_hull hull;
    zm_water water;
    zm_holtrop_hull prep;
    zm_resistance res;
    int blades, have_ow;
    double area_ratio, pitch_ratio, J;
    zm_open_water ow;
} ref_case;

/* One line of a case: its keyword in kw, the rest in arg. */
static void case_line(ref_case *c, const char *file, int ln, const char *kw, char *arg)
{
    zm_error err = {0};
    char a[64];
    double v, t;
    if (!strcmp(kw, "source")) {
        snprintf(c->source, sizeof c->source, "%s", arg);
    } else if (!strcmp(kw, "method")) {
        /* bseries: the propeller and at_j lines; holtrop*: hull, water, prepare, speed_kn */
        cr_assert(!strcmp(arg, "holtrop1982") || !strcmp(arg, "holtrop1984") ||
                      !strcmp(arg, "bseries"),
                  "%s:%d: method %s", file, ln, arg);
        c->method = !strcmp(arg, "holtrop1982") ? ZM_RES_HOLTROP1982 : ZM_RES_HOLTROP1984;
    } else if (!strcmp(kw, "hull")) {
        char val[64];
        cr_assert_eq(sscanf(arg, "%63s %63s", a, val), 2, "%s:%d: hull FIELD VALUE", file, ln);
        if (!strcmp(a, "screws")) {
            c->hull.screws = atoi(val);
            return;
        }
        double *p = member(HULL_FIELDS, &c->hull, a);
        cr_assert(p, "%s:%d: no hull field %s", file, ln, a);
        *p = !strcmp(val, "unset") ? ZM_UNSET : strtod(val, NULL);
    } else if (!strcmp(kw, "water")) {
        cr_assert_eq(sscanf(arg, "%lf %lf", &c->water.rho_kg_m3, &c->water.nu_m2_s), 2,
                     "%s:%d: water RHO NU", file, ln);
    } else if (!strcmp(kw, "prepare")) {
        cr_assert_eq(zm_holtrop_prepare(&c->hull, c->method, &c->prep, NULL, &err), ZM_OK,
                     "%s:%d (%s): %s", file, ln, c->name, err.msg);
        c->have_prep = 1;
    } else if (!strcmp(kw, "speed_kn")) {
        zm_warnings w = {0};
        cr_assert_eq(zm_holtrop_resistance(&c->hull, c->method, &c->water,
                                           strtod(arg, NULL) * KNOT_MPS, &c->res, &w, &err),
                     ZM_OK, "%s:%d (%s): %s", file, ln, c->name, err.msg);
        c->have_speed = 1;
    } else if (!strcmp(kw, "propeller")) {
        cr_assert_eq(sscanf(arg, "%d %lf %lf", &c->blades, &c->area_ratio, &c->pitch_ratio), 3,
                     "%s:%d: propeller Z AE_A0 P_D", file, ln);
    } else if (!strcmp(kw, "at_j")) {
        c->J = strtod(arg, NULL);
        cr_assert_eq(
            zm_bseries(c->blades, c->area_ratio, c->pitch_ratio, c->J, 0, &c->ow, NULL, &err),
            ZM_OK, "%s:%d (%s): %s", file, ln, c->name, err.msg);
        c->have_ow = 1;
    } else if (!strcmp(kw, "expect")) {
        cr_assert_eq(sscanf(arg, "%63s %lf %lf", a, &v, &t), 3, "%s:%d: expect QUANTITY VALUE TOL",
                     file, ln);
        double *p = NULL;
        if (!strncmp(a, "hull.", 5) && c->have_prep)
            p = member(PREP_FIELDS, &c->prep, a + 5);
        else if (!strncmp(a, "speed.", 6) && c->have_speed)
            p = member(RES_FIELDS, &c->res, a + 6);
        double kq10 = 10 * c->ow.kq;
        if (c->have_ow)
            p = !strcmp(a, "ow.kt")     ? &c->ow.kt
                : !strcmp(a, "ow.kq")   ? &c->ow.kq
                : !strcmp(a, "ow.kq10") ? &kq10
                : !strcmp(a, "ow.eta0") ? &c->ow.eta0
                                        : p;
        cr_assert(p, "%s:%d: %s unknown, or before its prepare/speed_kn/at_j line", file, ln, a);
        cr_assert(fabs(*p - v) <= t, "%s:%d (%s; %s): %s = %.8g, expected %.8g +- %.3g", file, ln,
                  c->name, c->source, a, *p, v, t);
    } else {
        cr_assert_fail("%s:%d: unknown keyword '%s'", file, ln, kw);
    }
}

/* Reads the cases of a case file and checks each; returns how many. */
static int run_cases(const char *file)
{
    char *text = read_text(file);
    ref_case c;
    int in_case = 0, ncases = 0, ln = 0;
    for (char *line = text, *next; line; line = next) {
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        ln++;
        while (*line == ' ')
            line++;
        if (!*line || *line == '#')
            continue;
        char kw[32];
        int n = 0;
        sscanf(line, "%31s %n", kw, &n);
        char *arg = line + n;
        if (!strcmp(kw, "case")) {
            cr_assert(!in_case, "%s:%d: case inside a case", file, ln);
            memset(&c, 0, sizeof c);
            c.hull = blank_hull();
            c.line = ln;
            snprintf(c.name, sizeof c.name, "%s", arg);
            in_case = 1;
        } else if (!strcmp(kw, "end")) {
            cr_assert(in_case, "%s:%d: end outside a case", file, ln);
            in_case = 0;
            ncases++;
        } else {
            cr_assert(in_case, "%s:%d: '%s' outside a case", file, ln, kw);
            case_line(&c, file, ln, kw, arg);
        }
    }
    cr_assert(!in_case, "%s: the last case has no end", file);
    free(text);
    return ncases;
}

/* tests/cases/holtrop.case: the published Holtrop & Mennen (1982) example,
 * every printed intermediate of the hull and of the 25 kn speed. */
Test(cases, holtrop)
{
    cr_assert_geq(run_cases(CASES "holtrop.case"), 1);
}

/* tests/cases/bseries.case: Wageningen B-series open-water values,
 * Kuiper's (1992) printed tables and an independent transcription. */
Test(cases, bseries)
{
    cr_assert_geq(run_cases(CASES "bseries.case"), 1);
}
