/* Hull form of a ship in one loading condition: the inputs of the
 * calm-water resistance, added-resistance, manoeuvring and seakeeping methods.
 * Lengths in m, areas in m^2, volumes in m^3, angles in rad.
 * "ZM_UNSET" (NaN) marks an optional quantity the method estimates itself.
 * Layer: core
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_HULL_H
#define ZERMELO_HULL_H

#include <math.h>

#ifdef __cplusplus
extern "C" {
#endif

#define ZM_UNSET ((double)NAN)
static inline int zm_is_set(double x) { return !isnan(x); }

typedef struct zm_hull {
    double lpp_m;             /* length between perpendiculars */
    double lwl_m;             /* waterline length (Holtrop's L) */
    double loa_m;             /* length over all */
    double beam_m;            /* moulded breadth B */
    double draught_fore_m;    /* T_F at the forward perpendicular */
    double draught_aft_m;     /* T_A at the aft perpendicular */
    double displacement_m3;   /* moulded volume of displacement */
    double lcb_pct;           /* Holtrop lcb: % of Lwl, forward of Lwl/2 positive */
    double cm;                /* midship section coefficient C_M */
    double cwp;               /* waterplane area coefficient C_WP */
    double bulb_area_m2;      /* A_BT, transverse bulb area at the FP (0 = no bulb) */
    double bulb_centre_m;     /* h_B, height of the A_BT centroid above the keel */
    double transom_area_m2;   /* A_T, immersed transom area at rest */
    double wetted_surface_m2; /* S of the bare hull; ZM_UNSET = Holtrop's estimate */
    double half_entrance_rad; /* i_E; ZM_UNSET = Holtrop's estimate */
    double stern_coefficient; /* C_stern: -25 pram/gondola, -10 V, 0 normal, +10 U-Hogner */
    double appendage_area_m2; /* S_APP, wetted area of appendages */
    double appendage_k2;      /* (1+k2)_eq of the appendages */
    double roughness_m;       /* hull roughness k_s; dC_A added above 150e-6 m (Holtrop 1984) */
    double entrance_length_m; /* L_E, bow to start of parallel body on WL; ZM_UNSET = estimate */
    double run_length_m;      /* L_R, end of parallel body to stern on WL; ZM_UNSET = estimate */
    double kyy;               /* pitch radius of gyration / Lpp (typ. 0.25) */
    double kxx;               /* roll radius of gyration / B (typ. 0.35-0.40) */
    double gm_m;              /* transverse metacentric height GM_T */
    int screws;               /* number of propellers (1 or 2) */
} zm_hull;

/* Derived quantities, all from the fields above. */
static inline double zm_hull_mean_draught(const zm_hull *h)
{
    return 0.5 * (h->draught_fore_m + h->draught_aft_m);
}
/* Block coefficient on the waterline length, C_B = V/(Lwl B T). */
static inline double zm_hull_cb(const zm_hull *h)
{
    return h->displacement_m3 / (h->lwl_m * h->beam_m * zm_hull_mean_draught(h));
}

#ifdef __cplusplus
}
#endif
#endif
