/* The local bound of the current (zm_forecast_max_current_in, forecast.h),
 * from which the router's A* takes each edge's speed bound: never below
 * what sampling gives anywhere in the box at any time (else the search
 * would not be exact), at most the global bound, and near the weak current
 * where the box is far from the strong one (else it would not help).
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include <math.h>
#include <stdlib.h>

#include "support/field_fixture.h"
#include "zermelo/forecast.h"

#define T0 1767225600.0 /* 2026-01-01T00:00Z (date -u -d 2026-01-01 +%s) */

/* A jet: u = 2 m/s in the columns 30-32 of a 1 deg grid (lon -50..49),
 * growing from 1.2 to 2 m/s over the 3 times; elsewhere u = 0.2, v = -0.1
 * m/s. Rows 0-40 (lat 0..40). */
static double cur_u(int k, int i)
{
    return i >= 30 && i <= 32 ? 1.2 + 0.4 * k : 0.2;
}

static zm_forecast *jet(int periodic)
{
    zm_forecast *fc = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_forecast_create(&fc, &err), ZM_OK);
    int nlon = periodic ? 360 : 100;
    double lon0 = periodic ? 0 : -50;
    for (int r = 0; r < 2; r++) {
        zm_field_role role = r ? ZM_ROLE_CURRENT_V : ZM_ROLE_CURRENT_U;
        zm_field f = zt_field_grid(role, "mem", 3, T0, 3600, 41, 0, 1, nlon, lon0, 1);
        for (int k = 0; k < 3; k++)
            for (int j = 0; j < 41; j++)
                for (int i = 0; i < nlon; i++)
                    f.data[((size_t)k * 41 + j) * (size_t)nlon + (size_t)i] =
                        (float)(r ? -0.1 : cur_u(k, i));
        cr_assert_eq(zm_forecast_add_field(fc, &f, &err), ZM_OK, "%s", err.msg);
    }
    return fc;
}

static unsigned long long seed = 77;
static double rnd(void)
{
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(seed >> 11) / 9007199254740992.0;
}

/* Random boxes (up to 6 deg wide, some across the jet, longitudes also a
 * turn east or west): the bound is at least the current sampled at random
 * points and times within the box (4000 of them), at most the global
 * bound; the tiles are 8 x 8 nodes with one cell of margin, so a box more
 * than 17 columns west of the jet sees the weak current only. */
Test(current_bound, holds_in_every_box_and_is_local)
{
    zm_forecast *fc = jet(0);
    double global = zm_forecast_max_current(fc);
    cr_assert_float_eq(global, hypot(2.0, 0.1), 1e-6); /* float values */
    for (int n = 0; n < 4000; n++) {
        double la0 = 40 * rnd(), lo0 = -50 + 99 * rnd();
        double la1 = fmin(la0 + 6 * rnd(), 40), lo1 = fmin(lo0 + 6 * rnd(), 49);
        double turn = 360.0 * (n % 3 - 1);
        double b = zm_forecast_max_current_in(fc, la0, la1, lo0 + turn, lo1 + turn);
        cr_assert_leq(b, global + 1e-12);
        double t = T0 + 7200 * rnd(), la = la0 + (la1 - la0) * rnd(),
               lo = lo0 + (lo1 - lo0) * rnd();
        double u = 0, v = 0;
        cr_assert_eq(zm_forecast_sample_role(fc, ZM_ROLE_CURRENT_U, t, la, lo, &u), ZM_SAMPLE_OK);
        cr_assert_eq(zm_forecast_sample_role(fc, ZM_ROLE_CURRENT_V, t, la, lo, &v), ZM_SAMPLE_OK);
        /* the sampler rounds in single precision: 1e-6 m/s */
        cr_assert_geq(b + 1e-6, hypot(u, v), "box %g..%g, %g..%g: bound %g, sampled %g", la0, la1,
                      lo0, lo1, b, hypot(u, v));
    }
    /* far west of the jet (columns 0-10, lon -50..-40): the weak current */
    cr_assert_float_eq(zm_forecast_max_current_in(fc, 5, 20, -50, -40), hypot(0.2, 0.1), 1e-6);
    /* across it: the jet's strongest */
    cr_assert_float_eq(zm_forecast_max_current_in(fc, 5, 6, -19, -18), hypot(2.0, 0.1), 1e-6);
    zm_forecast_destroy(fc);
}

/* On a global (periodic) grid a box across the seam at 0 E, given in
 * either turn, finds the columns on both sides. */
Test(current_bound, periodic_grid_across_the_seam)
{
    zm_forecast *fc = jet(1); /* the jet at 30-32 E */
    cr_assert_float_eq(zm_forecast_max_current_in(fc, 5, 10, -3, 2), hypot(0.2, 0.1), 1e-6);
    cr_assert_float_eq(zm_forecast_max_current_in(fc, 5, 10, 357, 362), hypot(0.2, 0.1), 1e-6);
    cr_assert_float_eq(zm_forecast_max_current_in(fc, 5, 10, 28 - 360, 29 - 360), hypot(2.0, 0.1),
                       1e-6);
    zm_forecast_destroy(fc);
}
