/* Ship description files (INI via libinih; keys in ships/README.md): units to
 * SI, loading conditions resolved over the [hull]/[superstructure] defaults
 * after the whole file is read, errors naming file, line, section and key.
 * SPDX-License-Identifier: MIT */
#include "../core/parse.h"
#include "zermelo/ship_file.h"
#include "zermelo/rao_file.h" /* RAO tables of [seakeeping] */

#include <ctype.h>
#include <errno.h>
#include <gsl/gsl_math.h>
#include <ini.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Unit conversions of the file's units to SI. */
#define DEG (M_PI / 180.0)       /* deg -> rad */
#define KILO 1e3                 /* kW -> W, kN -> N */
#define RPM (1.0 / 60.0)         /* rpm -> rev/s */
#define PCT 1e-2                 /* % -> fraction */
#define G_KWH (1e-3 / 3.6e6)     /* g/kWh -> kg/J */
#define MICRO 1e-6               /* um -> m */

/* NAN and INFINITY are float constants: cast, for clang's -Wdouble-promotion. */
#define UNSET ((double)ZM_UNSET)
#define INF ((double)INFINITY)

/* Minimum over L of the IMO GHG-3 SFOC curve 0.455 L^2 - 0.710 L + 1.280
 * (Jalkanen et al. 2012; IMO Third GHG Study 2014), at L = 0.710/0.910: 1.28 -
 * 0.710^2/(4 0.455) = 1.00302. Used to give SFOC_base from a measured curve. */
#define GHG3_MIN (1.280 - 0.710 * 0.710 / (4.0 * 0.455))

enum { S_SHIP, S_HULL, S_SUPER, S_COND, S_PROP, S_RUDDER, S_MANO, S_ENGINE, S_SEAK, S_CORR, S_COUNT };
static const char *const section_names[S_COUNT] = {
    "ship",   "hull",        "superstructure", "condition", "propeller",
    "rudder", "manoeuvring", "engine",         "seakeeping", "corrections"};

enum { V_NUM, V_INT, V_STR, V_TABLE };

/* id, key, section, kind, factor from the file's unit to SI */
#define KEY_LIST(X)                                                                                \
    X(K_NAME, "name", S_SHIP, V_STR, 1)                                                            \
    X(K_TYPE, "type", S_SHIP, V_STR, 1)                                                            \
    X(K_DWT, "deadweight_t", S_SHIP, V_NUM, 1)                                                     \
    X(K_VSERV, "service_speed_kn", S_SHIP, V_NUM, ZM_KNOT_MPS)                                            \
    X(K_DEFCOND, "default_condition", S_SHIP, V_STR, 1)                                            \
    X(K_RESMETH, "resistance_method", S_SHIP, V_STR, 1)                                            \
    X(K_RESCURVE, "resistance_curve", S_SHIP, V_TABLE, 1)                                          \
    X(K_WAVEMETH, "wave_method", S_SHIP, V_STR, 1)                                                 \
    X(K_SPECTRUM, "spectrum", S_SHIP, V_STR, 1)                                                    \
    X(K_SPREADING, "spreading", S_SHIP, V_STR, 1)                                                  \
    X(K_RHO, "water_density_kg_m3", S_SHIP, V_NUM, 1)                                              \
    X(K_NU, "water_viscosity_m2_s", S_SHIP, V_NUM, 1)                                              \
    X(K_LPP, "lpp_m", S_HULL, V_NUM, 1)                                                            \
    X(K_LWL, "lwl_m", S_HULL, V_NUM, 1)                                                            \
    X(K_LOA, "loa_m", S_HULL, V_NUM, 1)                                                            \
    X(K_BEAM, "beam_m", S_HULL, V_NUM, 1)                                                          \
    X(K_TF, "draught_fore_m", S_HULL, V_NUM, 1)                                                    \
    X(K_TA, "draught_aft_m", S_HULL, V_NUM, 1)                                                     \
    X(K_DISP, "displacement_m3", S_HULL, V_NUM, 1)                                                 \
    X(K_LCB, "lcb_pct", S_HULL, V_NUM, 1) /* stays in % (zm_hull.lcb_pct, Holtrop) */              \
    X(K_CM, "cm", S_HULL, V_NUM, 1)                                                                \
    X(K_CWP, "cwp", S_HULL, V_NUM, 1)                                                              \
    X(K_ABT, "bulb_area_m2", S_HULL, V_NUM, 1)                                                     \
    X(K_HB, "bulb_centre_m", S_HULL, V_NUM, 1)                                                     \
    X(K_AT, "transom_area_m2", S_HULL, V_NUM, 1)                                                   \
    X(K_S, "wetted_surface_m2", S_HULL, V_NUM, 1)                                                  \
    X(K_IE, "half_entrance_deg", S_HULL, V_NUM, DEG)                                               \
    X(K_CSTERN, "stern_coefficient", S_HULL, V_NUM, 1)                                             \
    X(K_SAPP, "appendage_area_m2", S_HULL, V_NUM, 1)                                               \
    X(K_K2, "appendage_k2", S_HULL, V_NUM, 1)                                                      \
    X(K_KS, "roughness_um", S_HULL, V_NUM, MICRO)                                                  \
    X(K_LE, "entrance_length_m", S_HULL, V_NUM, 1)                                                 \
    X(K_LR, "run_length_m", S_HULL, V_NUM, 1)                                                      \
    X(K_KYY, "kyy", S_HULL, V_NUM, 1)                                                              \
    X(K_KXX, "kxx", S_HULL, V_NUM, 1)                                                              \
    X(K_GM, "gm_m", S_HULL, V_NUM, 1)                                                              \
    X(K_FB, "freeboard_fp_m", S_HULL, V_NUM, 1)                                                    \
    X(K_SCREWS, "screws", S_HULL, V_INT, 1)                                                        \
    X(K_AXV, "frontal_area_m2", S_SUPER, V_NUM, 1)                                                 \
    X(K_AYV, "lateral_area_m2", S_SUPER, V_NUM, 1)                                                 \
    X(K_AOD, "superstructure_lateral_area_m2", S_SUPER, V_NUM, 1)                                  \
    X(K_CMC, "lateral_centroid_x_m", S_SUPER, V_NUM, 1)                                            \
    X(K_HC, "lateral_centroid_height_m", S_SUPER, V_NUM, 1)                                        \
    X(K_HBR, "bridge_height_m", S_SUPER, V_NUM, 1)                                                 \
    X(K_BTYPE, "blendermann_type", S_SUPER, V_INT, 1)                                              \
    X(K_ZREF, "wind_height_m", S_SUPER, V_NUM, 1)                                                  \
    X(K_WINDTAB, "wind_coefficients", S_SUPER, V_TABLE, 1)                                         \
    X(K_D, "diameter_m", S_PROP, V_NUM, 1)                                                         \
    X(K_PD, "pitch_ratio", S_PROP, V_NUM, 1)                                                       \
    X(K_EAR, "area_ratio", S_PROP, V_NUM, 1)                                                       \
    X(K_Z, "blades", S_PROP, V_INT, 1)                                                             \
    X(K_PX, "x_m", S_PROP, V_NUM, 1)                                                               \
    X(K_SHAFT, "shaft_height_m", S_PROP, V_NUM, 1)                                                 \
    X(K_KTKQ, "kt_kq_table", S_PROP, V_TABLE, 1)                                                   \
    X(K_W, "wake_fraction", S_PROP, V_NUM, 1)                                                      \
    X(K_T, "thrust_deduction", S_PROP, V_NUM, 1)                                                   \
    X(K_ETAR, "relative_rotative_efficiency", S_PROP, V_NUM, 1)                                    \
    X(K_AR, "area_m2", S_RUDDER, V_NUM, 1)                                                         \
    X(K_HR, "span_m", S_RUDDER, V_NUM, 1)                                                          \
    X(K_RX, "x_m", S_RUDDER, V_NUM, 1)                                                             \
    X(K_DMAX, "max_angle_deg", S_RUDDER, V_NUM, DEG)                                               \
    X(K_TR, "t_r", S_RUDDER, V_NUM, 1)                                                             \
    X(K_AH, "a_h", S_RUDDER, V_NUM, 1)                                                             \
    X(K_XH, "x_h_ratio", S_RUDDER, V_NUM, 1)                                                       \
    X(K_GAMMA, "gamma_r", S_RUDDER, V_NUM, 1)                                                      \
    X(K_EPS, "epsilon", S_RUDDER, V_NUM, 1)                                                        \
    X(K_KAPPA, "kappa", S_RUDDER, V_NUM, 1)                                                        \
    X(K_LRR, "l_r_ratio", S_RUDDER, V_NUM, 1)                                                      \
    X(K_XVV, "xvv", S_MANO, V_NUM, 1)                                                              \
    X(K_XVVVV, "xvvvv", S_MANO, V_NUM, 1)                                                          \
    X(K_YV, "yv", S_MANO, V_NUM, 1)                                                                \
    X(K_YVVV, "yvvv", S_MANO, V_NUM, 1)                                                            \
    X(K_NV, "nv", S_MANO, V_NUM, 1)                                                                \
    X(K_NVVV, "nvvv", S_MANO, V_NUM, 1)                                                            \
    X(K_MCRP, "mcr_power_kw", S_ENGINE, V_NUM, KILO)                                               \
    X(K_MCRN, "mcr_rpm", S_ENGINE, V_NUM, RPM)                                                     \
    X(K_GEAR, "gear_ratio", S_ENGINE, V_NUM, 1)                                                    \
    X(K_ETAS, "shaft_efficiency", S_ENGINE, V_NUM, 1)                                              \
    X(K_SERV, "service_power_pct", S_ENGINE, V_NUM, PCT)                                           \
    X(K_MAXN, "max_rpm_pct", S_ENGINE, V_NUM, PCT)                                                 \
    X(K_OVN, "overload_rpm_pct", S_ENGINE, V_NUM, PCT)                                             \
    X(K_OVP, "overload_power_pct", S_ENGINE, V_NUM, PCT)                                           \
    X(K_CORNER, "torque_corner_rpm_pct", S_ENGINE, V_NUM, PCT)                                     \
    X(K_OVMEP, "overload_mep_pct", S_ENGINE, V_NUM, PCT)                                           \
    X(K_MINN, "min_rpm_pct", S_ENGINE, V_NUM, PCT)                                                 \
    X(K_SFOC, "sfoc_base_g_kwh", S_ENGINE, V_NUM, G_KWH)                                           \
    X(K_SFOCTAB, "sfoc_curve", S_ENGINE, V_TABLE, 1)                                               \
    X(K_CO2, "co2_factor", S_ENGINE, V_NUM, 1)                                                     \
    X(K_WHX, "wheelhouse_x_m", S_SEAK, V_NUM, 1)                                                   \
    X(K_WHZ, "wheelhouse_height_m", S_SEAK, V_NUM, 1)                                              \
    X(K_SLX, "slamming_x_m", S_SEAK, V_NUM, 1)                                                     \
    X(K_TROLL, "roll_period_s", S_SEAK, V_NUM, 1)                                                  \
    X(K_MUV, "roll_damping_viscous", S_SEAK, V_NUM, 1)                                             \
    X(K_CRIT, "criteria", S_SEAK, V_STR, 1)                                                        \
    X(K_RAOTAB, "rao_table", S_SEAK, V_STR, 1)                                                     \
    /* warning/limit pairs in the order of ZM_CRIT_* (seakeeping.h) */                             \
    X(K_AFPW, "acc_vert_fp_warning_g", S_SEAK, V_NUM, ZM_G)                                        \
    X(K_AFPL, "acc_vert_fp_limit_g", S_SEAK, V_NUM, ZM_G)                                          \
    X(K_ABRW, "acc_vert_bridge_warning_g", S_SEAK, V_NUM, ZM_G)                                    \
    X(K_ABRL, "acc_vert_bridge_limit_g", S_SEAK, V_NUM, ZM_G)                                      \
    X(K_ALATW, "acc_lat_bridge_warning_g", S_SEAK, V_NUM, ZM_G)                                    \
    X(K_ALATL, "acc_lat_bridge_limit_g", S_SEAK, V_NUM, ZM_G)                                      \
    X(K_ROLLW, "roll_warning_deg", S_SEAK, V_NUM, DEG)                                             \
    X(K_ROLLL, "roll_limit_deg", S_SEAK, V_NUM, DEG)                                               \
    X(K_SLAMW, "slamming_warning", S_SEAK, V_NUM, 1)                                               \
    X(K_SLAML, "slamming_limit", S_SEAK, V_NUM, 1)                                                 \
    X(K_WETW, "deck_wetness_warning", S_SEAK, V_NUM, 1)                                            \
    X(K_WETL, "deck_wetness_limit", S_SEAK, V_NUM, 1)                                              \
    X(K_PROPW, "propeller_emergence_warning", S_SEAK, V_NUM, 1)                                    \
    X(K_PROPL, "propeller_emergence_limit", S_SEAK, V_NUM, 1)                                     \
    X(K_FCALM, "calm_resistance_factor", S_CORR, V_NUM, 1)                                         \
    X(K_FWIND, "wind_factor", S_CORR, V_NUM, 1)                                                    \
    X(K_FWAVE, "wave_factor", S_CORR, V_NUM, 1)

#define KEY_ENUM(id, name, sec, kind, scale) id,
enum { KEY_LIST(KEY_ENUM) K_COUNT };

static const struct keydef {
    const char *name;
    int sec;
    int kind;
    double scale;
} keys[K_COUNT] = {
#define KEY_DEF(id, name, sec, kind, scale) {name, sec, kind, scale},
    KEY_LIST(KEY_DEF)
#undef KEY_DEF
};

/* Ship types of [ship] type and the row of Blendermann's (1994) table used
 * when blendermann_type is not given (rows as numbered at
 * ZM_BLENDERMANN_TYPES, zermelo/ship.h: 1 car carrier, 2 cargo vessel
 * loaded, 4 container ship loaded, 8 ferry, 10 LNG tanker, 12 passenger
 * liner, 15 tanker loaded). */
static const struct {
    const char *name;
    int blendermann;
} ship_types[] = {
    {"bulk carrier", 2}, {"tanker", 15},     {"container ship", 4}, {"general cargo", 2},
    {"lng carrier", 10}, {"car carrier", 1}, {"ferry", 8},          {"passenger", 12},
};
#define N_TYPES ((int)(sizeof ship_types / sizeof ship_types[0]))

/* Keys people write that are not inputs. */
static const struct {
    const char *key, *hint;
} hints[] = {
    {"cb", "C_B is not an input: it follows from displacement_m3 / (lwl_m beam_m T)"},
    {"cp", "C_P is not an input: it follows from C_B / cm"},
};

enum { T_RES, T_WIND, T_KTKQ, T_SFOC };
#define MAX_TABLES ((int)(sizeof((zm_ship *)0)->owned_tables / sizeof(zm_table *)))

/* A value as written: line 0 = not given. num is in the file's unit. */
typedef struct entry {
    int line;
    double num;
    char *text;
} entry;

typedef struct section {
    int kind;                     /* S_* */
    int line;                     /* line of the [header] */
    char label[ZM_NAME_LEN + 16]; /* "[hull]", "[condition loaded]" */
    char cname[ZM_NAME_LEN];      /* condition name */
    entry e[K_COUNT];
} section;

/* A resolved value with where it came from, for messages. */
typedef struct val {
    int k;
    double v;            /* SI */
    double raw;          /* as written, or the default, in the file's unit */
    const char *text;    /* as written; NULL = default */
    int line;            /* of the value, or of the section header if defaulted */
    const section *from; /* section that gave it; NULL = default */
    const section *cond; /* condition being resolved, or NULL */
} val;

typedef struct loaded_table {
    int kind;
    char path[512];
    zm_table *t;
} loaded_table;

typedef struct ctx {
    const char *path;
    FILE *fp;
    char *buf;
    size_t bufcap;
    int lineno;
    section *single[S_COUNT]; /* the sections that occur once (S_COND unused) */
    section *cond[ZM_MAX_CONDITIONS];
    int ncond;
    section *cur; /* section the next key belongs to */
    int failed;
    zm_error e;
    zm_warnings *warn;
    loaded_table tabs[MAX_TABLES];
    int ntabs;
    val sv[K_COUNT]; /* ship-level values */
} ctx;

__attribute__((format(printf, 6, 7))) static int fail(ctx *c, int code, int line, const char *label,
                                                      const char *key, const char *fmt, ...)
{
    if (c->failed)
        return c->e.code;
    char what[ZM_ERROR_MSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    c->failed = 1;
    return zm_error_set(&c->e, code, "%s:%d: %s%s%s%s%s", c->path, line, label ? label : "",
                        label && key ? " " : "", key ? key : "", label || key ? ": " : "", what);
}

static const char *val_label(const ctx *c, const val *v)
{
    const section *s = v->from ? v->from : v->cond ? v->cond : c->single[keys[v->k].sec];
    static const char *const plain[S_COUNT] = {"[ship]",        "[hull]",      "[superstructure]",
                                               "[condition]",   "[propeller]", "[rudder]",
                                               "[manoeuvring]", "[engine]",    "[seakeeping]"};
    return s ? s->label : plain[keys[v->k].sec];
}

static void in_cond(const val *v, char *buf, size_t n)
{
    if (v->cond && v->from != v->cond)
        snprintf(buf, n, " in condition '%s'", v->cond->cname);
    else
        buf[0] = '\0';
}

/* Error about a resolved value: "path:line: [section] key: what (got X)". */
__attribute__((format(printf, 4, 5))) static int bad(ctx *c, int code, const val *v,
                                                     const char *fmt, ...)
{
    char what[300], where[ZM_NAME_LEN + 20];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    in_cond(v, where, sizeof where);
    if (v->text)
        return fail(c, code, v->line, val_label(c, v), keys[v->k].name, "%s (got %s)%s", what,
                    v->text, where);
    return fail(c, code, v->line, val_label(c, v), keys[v->k].name, "%s (default %g)%s", what,
                v->raw, where);
}

__attribute__((format(printf, 3, 4))) static void warnv(ctx *c, const val *v, const char *fmt, ...)
{
    char what[200], where[ZM_NAME_LEN + 20];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    in_cond(v, where, sizeof where);
    zm_warn(c->warn, "%s:%d: %s %s: %s%s", c->path, v->line, val_label(c, v), keys[v->k].name, what,
            where);
}

static int missing(ctx *c, const section *cond, int k)
{
    const section *s = c->single[keys[k].sec];
    if (cond)
        return fail(c, ZM_EPARSE, cond->line, cond->label, keys[k].name,
                    "required key missing (give it in [%s] or in %s)", section_names[keys[k].sec],
                    cond->label);
    if (s)
        return fail(c, ZM_EPARSE, s->line, s->label, keys[k].name, "required key missing");
    return fail(c, ZM_EPARSE, 0, NULL, NULL,
                "[%s] %s: required key missing (the file has no [%s] section)",
                section_names[keys[k].sec], keys[k].name, section_names[keys[k].sec]);
}

/* Looks key k up in the condition (if any), then in its own section. */
static int get(ctx *c, const section *cond, int k, int required, double dflt, val *v)
{
    const section *own = c->single[keys[k].sec];
    const section *s = cond && cond->e[k].line ? cond : own;
    memset(v, 0, sizeof *v);
    v->k = k;
    v->cond = cond;
    if (s && s->e[k].line) {
        v->from = s;
        v->text = s->e[k].text;
        v->line = s->e[k].line;
        v->raw = s->e[k].num;
        v->v = v->raw * keys[k].scale;
        return ZM_OK;
    }
    v->line = cond ? cond->line : own ? own->line : 0;
    if (required)
        return missing(c, cond, k);
    v->raw = dflt;
    v->v = dflt * keys[k].scale;
    return ZM_OK;
}

static int pos(ctx *c, const val *v)
{
    return zm_is_set(v->raw) && !(v->raw > 0) ? bad(c, ZM_ERANGE, v, "must be positive") : ZM_OK;
}

static int nonneg(ctx *c, const val *v)
{
    return zm_is_set(v->raw) && !(v->raw >= 0) ? bad(c, ZM_ERANGE, v, "must not be negative")
                                               : ZM_OK;
}

/* raw in [lo, hi] (or open ends); unset values pass. */
static int within(ctx *c, const val *v, double lo, int lo_open, double hi, int hi_open)
{
    double x = v->raw;
    if (!zm_is_set(x))
        return ZM_OK;
    if ((lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi))
        return ZM_OK;
    return bad(c, ZM_ERANGE, v, "must be in %c%g, %g%c", lo_open ? '(' : '[', lo, hi,
               hi_open ? ')' : ']');
}

/* ---------------------------------------------------------------- reading */

static int edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63)
        return 99;
    int row[64];
    for (size_t j = 0; j <= lb; j++)
        row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int up = row[j];
            int cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int best = diag + cost;
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

/* A misspelling is close: within 2 edits (or a third of the length), or
 * the known key is the written one plus a unit suffix. */
static int close_enough(const char *written, const char *known, int d)
{
    size_t n = strlen(written);
    if (n > 1 && strncasecmp(written, known, n) == 0 && known[n] == '_')
        return 1;
    return d <= 2 || d <= (int)(n / 3);
}

static int key_ok_in(int k, int kind)
{
    int sec = keys[k].sec;
    return sec == kind || (kind == S_COND && (sec == S_HULL || sec == S_SUPER));
}

static int find_key(int kind, const char *name)
{
    for (int k = 0; k < K_COUNT; k++)
        if (key_ok_in(k, kind) && strcmp(keys[k].name, name) == 0)
            return k;
    return -1;
}

static int unknown_key(ctx *c, const section *s, const char *name)
{
    for (size_t i = 0; i < sizeof hints / sizeof hints[0]; i++)
        if (strcasecmp(name, hints[i].key) == 0)
            return fail(c, ZM_EPARSE, c->lineno, s->label, name, "unknown key (%s)", hints[i].hint);
    for (int k = 0; k < K_COUNT; k++)
        if (!key_ok_in(k, s->kind) && strcmp(keys[k].name, name) == 0)
            return fail(c, ZM_EPARSE, c->lineno, s->label, name,
                        "unknown key in this section (it belongs in [%s])",
                        section_names[keys[k].sec]);
    int best = -1, bestd = 1000;
    for (int k = 0; k < K_COUNT; k++) {
        if (!key_ok_in(k, s->kind))
            continue;
        int d = edit_distance(name, keys[k].name);
        if (d < bestd && close_enough(name, keys[k].name, d)) {
            best = k;
            bestd = d;
        }
    }
    if (best >= 0)
        return fail(c, ZM_EPARSE, c->lineno, s->label, name, "unknown key (did you mean '%s'?)",
                    keys[best].name);
    return fail(c, ZM_EPARSE, c->lineno, s->label, name, "unknown key (see ships/README.md)");
}


/* Magnitudes no ship has, in the file's unit: beyond them a value is a typing
 * or unit error (a beam of 1e308 m, a length in mm), refused with its key
 * and line before anything is computed from it. Signs and the usual ranges
 * are checked later, per key (pos, nonneg, warnings). The bounds are the
 * largest ships built, with margin: Seawise Giant (1979, 458 m LOA, 24.6 m
 * draught, 565 000 t deadweight, 657 000 t displacement), Pioneering Spirit
 * (2014, 124 m beam), the largest marine diesels (80 MW, e.g. Wartsila
 * RT-flex96C) and propellers (about 11 m); SFOC below 72 g/kWh would be a
 * thermal efficiency above 100 % even on LNG (3600 / 50 MJ/kg). Every other
 * number of the format stays below a million in its unit. */
static const struct {
    int k;
    double lo, hi; /* |value| at most hi; value at least lo (when lo > 0) */
    const char *unit, *why;
} plausible[] = {
    {K_DWT, 0, 1e6, "t", "the largest ship carried 565 000 t"},
    {K_VSERV, 0, 60, "kn", "the fastest ships sail about 58 kn"},
    {K_LPP, 0, 500, "m", "the longest ship built was 458 m"},
    {K_LWL, 0, 500, "m", "the longest ship built was 458 m"},
    {K_LOA, 0, 500, "m", "the longest ship built was 458 m"},
    {K_BEAM, 0, 150, "m", "the widest ship built is 124 m"},
    {K_TF, 0, 40, "m", "the deepest draught built was 24.6 m"},
    {K_TA, 0, 40, "m", "the deepest draught built was 24.6 m"},
    {K_DISP, 0, 1e6, "m^3", "the largest ship displaced 657 000 t"},
    {K_S, 0, 1e5, "m^2", "the largest hulls wet about 45 000 m^2"},
    {K_ABT, 0, 1e4, "m^2", "larger than any midship section"},
    {K_AT, 0, 1e4, "m^2", "larger than any midship section"},
    {K_SAPP, 0, 1e4, "m^2", "larger than any midship section"},
    {K_AXV, 0, 1e5, "m^2", "larger than any ship's side"},
    {K_AYV, 0, 1e5, "m^2", "larger than any ship's side"},
    {K_AOD, 0, 1e5, "m^2", "larger than any ship's side"},
    {K_D, 0, 20, "m", "the largest propellers are about 11 m"},
    {K_MCRP, 0, 2e5, "kW", "the largest marine engines give 80 MW"},
    {K_MCRN, 0, 2e4, "rpm", "faster than any marine engine"},
    {K_SFOC, 72, 1000, "g/kWh", "below 72 the engine would be more than 100 % efficient"},
};
#define PLAUSIBLE_ANY 1e6 /* every other number, in its unit */

/* 0 if v is plausible for key k; else a message in why. */
static int implausible(int k, double v, char *why, size_t len)
{
    double lo = 0, hi = PLAUSIBLE_ANY;
    const char *unit = "", *reason = "no number of a ship file reaches a million in its unit";
    for (size_t i = 0; i < sizeof plausible / sizeof plausible[0]; i++)
        if (plausible[i].k == k) {
            lo = plausible[i].lo;
            hi = plausible[i].hi;
            unit = plausible[i].unit;
            reason = plausible[i].why;
        }
    if (fabs(v) <= hi && !(lo > 0 && v < lo))
        return 0;
    if (lo > 0)
        snprintf(why, len, "implausible value: outside %g-%g %s (%s)", lo, hi, unit, reason);
    else
        snprintf(why, len, "implausible value: beyond %g%s%s (%s)", hi, *unit ? " " : "", unit,
                 reason);
    return 1;
}

/* inih's handler: one key = value of the section the reader last saw. */
static int on_key(void *user, const char *section_name, const char *name, const char *value)
{
    ctx *c = user;
    (void)section_name; /* c->cur is the same section, with its line and full name */
    if (c->failed)
        return 1;
    section *s = c->cur;
    if (!s) {
        fail(c, ZM_EPARSE, c->lineno, NULL, name, "key before the first [section] (got '%s')",
             value);
        return 1;
    }
    if (!*name) {
        fail(c, ZM_EPARSE, c->lineno, s->label, NULL, "a line 'key = value' without a key");
        return 1;
    }
    int k = find_key(s->kind, name);
    if (k < 0) {
        unknown_key(c, s, name);
        return 1;
    }
    entry *e = &s->e[k];
    if (e->line) {
        fail(c, ZM_EPARSE, c->lineno, s->label, name,
             "duplicate key (first given on line %d) (got %s)", e->line, value);
        return 1;
    }
    if (keys[k].kind == V_NUM || keys[k].kind == V_INT) {
        if (zm_parse_finite(value, &e->num) != 0) {
            fail(c, ZM_EPARSE, c->lineno, s->label, name, "not a number (got '%s')%s", value,
                 strpbrk(value, "0123456789iInN") ? "; ship files take plain decimal "
                                                     "numbers (no unit, hexadecimal, inf or nan)"
                                                   : "");
            return 1;
        }
        char why[160];
        if (implausible(k, e->num, why, sizeof why)) {
            fail(c, ZM_ERANGE, c->lineno, s->label, name, "%s (got %s)", why, value);
            return 1;
        }
        if (keys[k].kind == V_INT && !(e->num == floor(e->num) && fabs(e->num) < 1e6)) {
            fail(c, ZM_EPARSE, c->lineno, s->label, name, "not a whole number (got '%s')", value);
            return 1;
        }
    } else if (!*value) {
        fail(c, ZM_EPARSE, c->lineno, s->label, name, "empty value");
        return 1;
    }
    e->text = strdup(value);
    if (!e->text) {
        fail(c, ZM_ENOMEM, c->lineno, s->label, name, "out of memory");
        return 1;
    }
    e->line = c->lineno;
    return 1;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

static section *new_section(ctx *c, int kind, const char *cname)
{
    section *s = calloc(1, sizeof *s);
    if (!s) {
        fail(c, ZM_ENOMEM, c->lineno, NULL, NULL, "out of memory");
        return NULL;
    }
    s->kind = kind;
    s->line = c->lineno;
    if (kind == S_COND) {
        snprintf(s->cname, sizeof s->cname, "%s", cname);
        snprintf(s->label, sizeof s->label, "[condition %s]", cname);
        c->cond[c->ncond++] = s;
    } else {
        snprintf(s->label, sizeof s->label, "[%s]", section_names[kind]);
        c->single[kind] = s;
    }
    return s;
}

/* A [section] line (already stripped of comments and blanks). */
static void begin_section(ctx *c, const char *line)
{
    char inner[256];
    size_t len = strlen(line);
    if (len < 2 || line[len - 1] != ']' || memchr(line + 1, ']', len - 2)) {
        fail(c, ZM_EPARSE, c->lineno, NULL, NULL,
             "malformed section header, expected '[name]' (got '%s')", line);
        return;
    }
    snprintf(inner, sizeof inner, "%.*s", (int)(len - 2), line + 1);
    char *name = trim(inner);
    char *rest = name;
    while (*rest && !isspace((unsigned char)*rest))
        rest++;
    if (*rest)
        *rest++ = '\0';
    rest = trim(rest);

    if (strcmp(name, "condition") == 0) {
        if (!*rest) {
            fail(c, ZM_EPARSE, c->lineno, "[condition]", NULL,
                 "a loading condition needs a name, e.g. [condition loaded]");
            return;
        }
        if (strlen(rest) >= ZM_NAME_LEN) {
            fail(c, ZM_EPARSE, c->lineno, NULL, NULL,
                 "[condition %s]: name longer than %d characters", rest, ZM_NAME_LEN - 1);
            return;
        }
        for (int i = 0; i < c->ncond; i++)
            if (strcmp(c->cond[i]->cname, rest) == 0) {
                fail(c, ZM_EPARSE, c->lineno, c->cond[i]->label, NULL,
                     "duplicate section (first on line %d)", c->cond[i]->line);
                return;
            }
        if (c->ncond == ZM_MAX_CONDITIONS) {
            fail(c, ZM_EPARSE, c->lineno, NULL, NULL,
                 "[condition %s]: more than %d loading conditions", rest, ZM_MAX_CONDITIONS);
            return;
        }
        c->cur = new_section(c, S_COND, rest);
        return;
    }
    for (int i = 0; i < S_COUNT; i++) {
        if (i == S_COND || strcmp(name, section_names[i]) != 0 || *rest)
            continue;
        if (c->single[i]) {
            fail(c, ZM_EPARSE, c->lineno, c->single[i]->label, NULL,
                 "duplicate section (first on line %d)", c->single[i]->line);
            return;
        }
        c->cur = new_section(c, i, NULL);
        return;
    }
    /* Unknown: suggest the nearest section name. */
    int best = -1, bestd = 1000;
    for (int i = 0; i < S_COUNT; i++) {
        int d = edit_distance(name, section_names[i]);
        if (d < bestd && close_enough(name, section_names[i], d)) {
            best = i;
            bestd = d;
        }
    }
    if (best == S_COND)
        fail(c, ZM_EPARSE, c->lineno, NULL, NULL,
             "%s: unknown section (did you mean '[condition %s]'?)", line, *rest ? rest : "NAME");
    else if (best >= 0 && !*rest)
        fail(c, ZM_EPARSE, c->lineno, NULL, NULL, "%s: unknown section (did you mean '[%s]'?)",
             line, section_names[best]);
    else
        fail(c, ZM_EPARSE, c->lineno, NULL, NULL,
             "%s: unknown section (known: [ship] [hull] [superstructure] [condition NAME] "
             "[propeller] [rudder] [manoeuvring] [engine] [seakeeping] [corrections])",
             line);
}

/* inih's reader: hands over one line at a time, so c->lineno is the line
 * inih is working on when it calls on_key (inih 55 passes no line numbers).
 * It removes comments ('#' or ';' at the start or after a blank) and leading
 * blanks (so that inih never takes an indented line for a continuation),
 * sees section headers itself (sections without keys count too) and stops
 * the parse at the first error by reporting end of file. */
static char *read_line(char *str, int num, void *stream)
{
    ctx *c = stream;
    if (c->failed || num < 2)
        return NULL;
    if (getline(&c->buf, &c->bufcap, c->fp) < 0)
        return NULL;
    c->lineno++;
    char *s = c->buf;
    if (c->lineno == 1 && strncmp(s, "\xEF\xBB\xBF", 3) == 0)
        s += 3; /* UTF-8 byte order mark */
    for (char *p = s; *p; p++)
        if ((*p == '#' || *p == ';') && (p == s || isspace((unsigned char)p[-1]))) {
            *p = '\0';
            break;
        }
    s = trim(s);
    size_t len = strlen(s);
    if ((int)len > num - 2) {
        fail(c, ZM_EPARSE, c->lineno, NULL, NULL,
             "line longer than %d characters without its comment", num - 2);
        return NULL;
    }
    if (*s == '[')
        begin_section(c, s);
    else if (*s && !strpbrk(s, "=:"))
        fail(c, ZM_EPARSE, c->lineno, NULL, NULL,
             "expected 'key = value' or '[section]' (got '%s')", s);
    if (c->failed)
        return NULL;
    memcpy(str, s, len);
    str[len] = '\n';
    str[len + 1] = '\0';
    return str;
}

/* ----------------------------------------------------------------- tables */

static int load_table(ctx *c, zm_ship *ship, const val *v, int kind, zm_table **out)
{
    static const char *const want[4][4] = {{"speed_kn", "resistance_kn"},
                                           {"angle_deg", "cx", "cy", "cn"},
                                           {"j", "kt", "kq"},
                                           {"load_pct", "sfoc_g_kwh"}};
    static const int nwant[4] = {2, 4, 3, 2};
    *out = NULL;
    if (!v->text)
        return ZM_OK;
    char full[512];
    const char *slash = strrchr(c->path, '/');
    int n;
    if (v->text[0] == '/' || !slash)
        n = snprintf(full, sizeof full, "%s", v->text);
    else
        n = snprintf(full, sizeof full, "%.*s/%s", (int)(slash - c->path), c->path, v->text);
    if (n < 0 || (size_t)n >= sizeof full)
        return bad(c, ZM_EIO, v, "table path too long");
    for (int i = 0; i < c->ntabs; i++)
        if (c->tabs[i].kind == kind && strcmp(c->tabs[i].path, full) == 0) {
            *out = c->tabs[i].t;
            return ZM_OK;
        }
    if (c->ntabs == MAX_TABLES)
        return bad(c, ZM_ERANGE, v, "more than %d different table files", MAX_TABLES);

    zm_error te;
    zm_table *t;
    int rc = zm_table_load_csv(full, want[kind], nwant[kind], &t, &te);
    if (rc)
        return bad(c, rc, v, "cannot use table: %s", te.msg);
    ship->owned_tables[c->ntabs] = t;
    c->tabs[c->ntabs].kind = kind;
    snprintf(c->tabs[c->ntabs].path, sizeof c->tabs[c->ntabs].path, "%s", full);
    c->tabs[c->ntabs].t = t;
    c->ntabs++;

    /* Convert to SI and check what the tabulated quantities allow. */
    for (int i = 0; i < t->rows; i++) {
        double *row = t->data + i * t->cols;
        switch (kind) {
        case T_RES:
            if (row[0] < 0 || row[1] < 0)
                return bad(c, ZM_ERANGE, v,
                           "table %s: data row %d: speed and resistance must not be negative", full,
                           i + 1);
            row[0] *= ZM_KNOT_MPS;
            row[1] *= KILO;
            break;
        case T_SFOC:
            if (!(row[0] > 0 && row[1] > 0))
                return bad(c, ZM_ERANGE, v, "table %s: data row %d: load and SFOC must be positive",
                           full, i + 1);
            row[0] *= PCT;
            row[1] *= G_KWH;
            break;
        default:
            break;
        }
    }
    if (kind == T_WIND && !(zm_table_at(t, 0, 0) <= 0 && zm_table_at(t, t->rows - 1, 0) >= 180))
        return bad(c, ZM_ERANGE, v, "table %s: angle_deg must cover 0 to 180 (got %g to %g)", full,
                   zm_table_at(t, 0, 0), zm_table_at(t, t->rows - 1, 0));
    /* Columns now hold SI values: say so in their names. */
    if (kind == T_RES) {
        snprintf(t->names[0], sizeof t->names[0], "speed_mps");
        snprintf(t->names[1], sizeof t->names[1], "total_n");
    } else if (kind == T_SFOC) {
        snprintf(t->names[0], sizeof t->names[0], "load_frac");
        snprintf(t->names[1], sizeof t->names[1], "sfoc_kg_j");
    }
    *out = t;
    return ZM_OK;
}

/* ------------------------------------------------------------- resolving */

static int copy_name(ctx *c, const val *v, char *dst, size_t n)
{
    if (strlen(v->text) >= n)
        return bad(c, ZM_ERANGE, v, "longer than %d characters", (int)n - 1);
    snprintf(dst, n, "%s", v->text);
    return ZM_OK;
}

/* Index of v's text among choices (case-insensitive), or an error. */
static int pick(ctx *c, const val *v, const char *const *choices, int n, int dflt, int *out)
{
    *out = dflt;
    if (!v->text)
        return ZM_OK;
    for (int i = 0; i < n; i++)
        if (strcasecmp(v->text, choices[i]) == 0) {
            *out = i;
            return ZM_OK;
        }
    char list[200] = "";
    size_t len = 0;
    for (int i = 0; i < n && len < sizeof list; i++)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s'%s'", i ? ", " : "", choices[i]);
    return bad(c, ZM_EPARSE, v, "unknown value, expected one of %s", list);
}

#define TRY(expr)                                                                                  \
    do {                                                                                           \
        int rc_ = (expr);                                                                          \
        if (rc_)                                                                                   \
            return rc_;                                                                            \
    } while (0)

static int resolve_ship(ctx *c, zm_ship *ship, int *blendermann_default)
{
    val *v = c->sv;
    TRY(get(c, NULL, K_NAME, 1, 0, &v[K_NAME]));
    TRY(get(c, NULL, K_TYPE, 1, 0, &v[K_TYPE]));
    TRY(get(c, NULL, K_DWT, 1, 0, &v[K_DWT]));
    TRY(get(c, NULL, K_VSERV, 1, 0, &v[K_VSERV]));
    TRY(get(c, NULL, K_DEFCOND, 0, UNSET, &v[K_DEFCOND]));
    TRY(get(c, NULL, K_RESMETH, 0, UNSET, &v[K_RESMETH]));
    TRY(get(c, NULL, K_RESCURVE, 0, UNSET, &v[K_RESCURVE]));
    TRY(get(c, NULL, K_WAVEMETH, 0, UNSET, &v[K_WAVEMETH]));
    TRY(get(c, NULL, K_SPECTRUM, 0, UNSET, &v[K_SPECTRUM]));
    TRY(get(c, NULL, K_SPREADING, 0, UNSET, &v[K_SPREADING]));
    /* Sea water at 15 degC (ITTC 7.5-02-01-03), as in types.h. */
    TRY(get(c, NULL, K_RHO, 0, ZM_RHO_SEA_WATER, &v[K_RHO]));
    TRY(get(c, NULL, K_NU, 0, 1.18831e-6, &v[K_NU]));

    TRY(copy_name(c, &v[K_NAME], ship->name, sizeof ship->name));
    int type = -1;
    for (int i = 0; i < N_TYPES; i++)
        if (strcasecmp(v[K_TYPE].text, ship_types[i].name) == 0)
            type = i;
    if (type < 0) {
        const char *names[N_TYPES];
        for (int i = 0; i < N_TYPES; i++)
            names[i] = ship_types[i].name;
        return pick(c, &v[K_TYPE], names, N_TYPES, 0, &type);
    }
    snprintf(ship->type, sizeof ship->type, "%s", ship_types[type].name);
    *blendermann_default = ship_types[type].blendermann;
    TRY(pos(c, &v[K_DWT]));
    TRY(pos(c, &v[K_VSERV]));
    ship->deadweight_t = v[K_DWT].v;
    ship->service_speed_mps = v[K_VSERV].v;

    static const char *const res[] = {"holtrop1984", "holtrop1982", "table"};
    static const int res_code[] = {ZM_RES_HOLTROP1984, ZM_RES_HOLTROP1982, ZM_RES_TABLE};
    static const char *const raw[] = {"snnm", "stawave2"};
    static const char *const spec[] = {"ittc", "jonswap"};
    static const char *const spread[] = {"cos2", "none"};
    int i;
    TRY(pick(c, &v[K_RESMETH], res, 3, 0, &i));
    ship->resistance_method = (zm_resistance_method)res_code[i];
    TRY(pick(c, &v[K_WAVEMETH], raw, 2, 0, &i));
    ship->waves.method = i ? ZM_RAW_STAWAVE2 : ZM_RAW_SNNM;
    TRY(pick(c, &v[K_SPECTRUM], spec, 2, 0, &i));
    ship->waves.spectrum = i ? ZM_SPECTRUM_JONSWAP : ZM_SPECTRUM_ITTC;
    TRY(pick(c, &v[K_SPREADING], spread, 2, 0, &i));
    ship->waves.spreading = i ? ZM_SPREADING_NONE : ZM_SPREADING_COS2;

    TRY(pos(c, &v[K_RHO]));
    TRY(pos(c, &v[K_NU]));
    if (v[K_RHO].v < 990 || v[K_RHO].v > 1040)
        warnv(c, &v[K_RHO], "%g kg/m^3 is not sea or fresh water (990-1040)", v[K_RHO].v);
    if (v[K_NU].v < 0.7e-6 || v[K_NU].v > 2.0e-6)
        warnv(c, &v[K_NU], "%g m^2/s is not water at 0-35 degC (0.7e-6 to 2.0e-6)", v[K_NU].v);
    ship->water.rho_kg_m3 = v[K_RHO].v;
    ship->water.nu_m2_s = v[K_NU].v;

    if (ship->resistance_method == ZM_RES_TABLE && !v[K_RESCURVE].text)
        return fail(c, ZM_EPARSE, v[K_RESMETH].line, "[ship]", "resistance_curve",
                    "required key missing (resistance_method = table)");
    TRY(load_table(c, ship, &v[K_RESCURVE], T_RES, &ship->resistance_curve));
    if (ship->resistance_curve && ship->resistance_method != ZM_RES_TABLE)
        warnv(c, &v[K_RESCURVE], "not used: resistance_method is %s",
              res[ship->resistance_method == ZM_RES_HOLTROP1982 ? 1 : 0]);
    return ZM_OK;
}

/* A checked condition's values (resolve_condition) stored in the hull and
 * windage of out. */
static void store_condition(const val *v, const section *cs, const zm_table *wind,
                            zm_condition *out)
{
    snprintf(out->name, sizeof out->name, "%s", cs->cname);
    zm_hull *h = &out->hull;
    h->lpp_m = v[K_LPP].v;
    h->lwl_m = v[K_LWL].v;
    h->loa_m = v[K_LOA].v;
    h->beam_m = v[K_BEAM].v;
    h->draught_fore_m = v[K_TF].v;
    h->draught_aft_m = v[K_TA].v;
    h->displacement_m3 = v[K_DISP].v;
    h->lcb_pct = v[K_LCB].v;
    h->cm = v[K_CM].v;
    h->cwp = v[K_CWP].v;
    h->bulb_area_m2 = v[K_ABT].v;
    h->bulb_centre_m = v[K_HB].v;
    h->transom_area_m2 = v[K_AT].v;
    h->wetted_surface_m2 = v[K_S].v;
    h->half_entrance_rad = v[K_IE].v;
    h->stern_coefficient = v[K_CSTERN].v;
    h->appendage_area_m2 = v[K_SAPP].v;
    h->appendage_k2 = v[K_K2].v;
    h->roughness_m = v[K_KS].v;
    h->entrance_length_m = v[K_LE].v;
    h->run_length_m = v[K_LR].v;
    h->kyy = v[K_KYY].v;
    h->kxx = v[K_KXX].v;
    h->gm_m = v[K_GM].v;
    h->screws = (int)v[K_SCREWS].raw;
    out->freeboard_fp_m = v[K_FB].v;
    zm_windage *w = &out->windage;
    w->loa_m = v[K_LOA].v;
    w->beam_m = v[K_BEAM].v;
    w->frontal_area_m2 = v[K_AXV].v;
    w->lateral_area_m2 = v[K_AYV].v;
    w->superstructure_lateral_area_m2 = v[K_AOD].v;
    w->lateral_centroid_x_m = v[K_CMC].v;
    w->lateral_centroid_height_m = v[K_HC].v;
    w->bridge_height_m = v[K_HBR].v;
    w->blendermann_type = (int)v[K_BTYPE].raw;
    w->wind_height_m = v[K_ZREF].v;
    w->coefficients = wind;
}

static int resolve_condition(ctx *c, zm_ship *ship, const section *cs, int blendermann_default,
                             zm_condition *out)
{
    val v[K_COUNT];
    static const int req[] = {K_LPP, K_LWL, K_LOA, K_BEAM, K_TF,  K_TA, K_DISP, K_LCB,
                              K_CM,  K_CWP, K_AXV, K_AYV,  K_AOD, K_HC, K_HBR};
    for (size_t i = 0; i < sizeof req / sizeof req[0]; i++)
        TRY(get(c, cs, req[i], 1, 0, &v[req[i]]));
    /* Defaults of ships/README.md; UNSET = ZM_UNSET, the method estimates it. */
    const struct {
        int k;
        double dflt;
    } opt[] = {
        {K_ABT, 0},    {K_HB, UNSET},      {K_AT, 0},
        {K_S, UNSET},  {K_IE, UNSET},      {K_CSTERN, 0},
        {K_SAPP, 0},   {K_K2, 1.5},        {K_KS, 150},
        {K_LE, UNSET}, {K_LR, UNSET},      {K_KYY, 0.25},
        {K_KXX, 0.38}, {K_GM, UNSET},      {K_FB, UNSET},
        {K_SCREWS, 1}, {K_CMC, 0},         {K_BTYPE, blendermann_default},
        {K_ZREF, 10},  {K_WINDTAB, UNSET},
    };
    for (size_t i = 0; i < sizeof opt / sizeof opt[0]; i++)
        TRY(get(c, cs, opt[i].k, 0, opt[i].dflt, &v[opt[i].k]));

    /* Impossible hulls. */
    static const int positive[] = {K_LPP, K_LWL, K_LOA, K_BEAM, K_TF, K_TA, K_DISP};
    for (size_t i = 0; i < sizeof positive / sizeof positive[0]; i++)
        TRY(pos(c, &v[positive[i]]));
    TRY(within(c, &v[K_CM], 0, 1, 1, 0));
    TRY(within(c, &v[K_CWP], 0, 1, 1, 0));
    double lpp = v[K_LPP].v, lwl = v[K_LWL].v, loa = v[K_LOA].v, b = v[K_BEAM].v;
    double tf = v[K_TF].v, ta = v[K_TA].v, t = 0.5 * (tf + ta);
    if (lwl < 0.8 * lpp || lwl > 1.2 * lpp)
        return bad(c, ZM_ERANGE, &v[K_LWL], "must lie within 0.8-1.2 lpp_m (%g m)", lpp);
    if (loa < lpp || loa < lwl)
        return bad(c, ZM_ERANGE, &v[K_LOA], "shorter than lpp_m (%g m) or lwl_m (%g m)", lpp, lwl);
    if (tf > b)
        return bad(c, ZM_ERANGE, &v[K_TF], "exceeds beam_m (%g m)", b);
    if (ta > b)
        return bad(c, ZM_ERANGE, &v[K_TA], "exceeds beam_m (%g m)", b);
    double cb = v[K_DISP].v / (lwl * b * t);
    if (cb > 1)
        return bad(c, ZM_ERANGE, &v[K_DISP], "gives C_B = V/(Lwl B T) = %.3f, above 1", cb);
    if (cb > v[K_CM].v)
        return bad(c, ZM_ERANGE, &v[K_DISP], "gives C_P = C_B/C_M = %.3f, above 1", cb / v[K_CM].v);
    if (!(fabs(v[K_LCB].v) < 50))
        return bad(c, ZM_ERANGE, &v[K_LCB], "puts the LCB outside the waterline (|lcb| < 50 %%)");
    TRY(nonneg(c, &v[K_ABT]));
    if (v[K_ABT].v > 0) {
        if (!zm_is_set(v[K_HB].v))
            return fail(c, ZM_EPARSE, v[K_ABT].line, val_label(c, &v[K_ABT]), "bulb_centre_m",
                        "required key missing (bulb_area_m2 > 0)");
        if (!(v[K_HB].v > 0 && v[K_HB].v < tf))
            return bad(c, ZM_ERANGE, &v[K_HB],
                       "must lie between the keel and draught_fore_m (%g m)", tf);
        if (v[K_ABT].v >= v[K_CM].v * b * tf)
            return bad(c, ZM_ERANGE, &v[K_ABT], "exceeds the midship section at T_F (%g m2)",
                       v[K_CM].v * b * tf);
    } else if (!zm_is_set(v[K_HB].v)) {
        v[K_HB].v = v[K_HB].raw = 0;
    }
    TRY(nonneg(c, &v[K_HB]));
    TRY(nonneg(c, &v[K_AT]));
    if (v[K_AT].v >= b * ta)
        return bad(c, ZM_ERANGE, &v[K_AT], "exceeds beam_m x draught_aft_m (%g m2)", b * ta);
    TRY(pos(c, &v[K_S]));
    TRY(within(c, &v[K_IE], 0, 1, 90, 1));
    /* Holtrop & Mennen (1982): C_stern from -25 (pram with gondola) to +10 (U/Hogner). */
    TRY(within(c, &v[K_CSTERN], -25, 0, 10, 0));
    TRY(nonneg(c, &v[K_SAPP]));
    TRY(within(c, &v[K_K2], 1, 0, INF, 0));
    TRY(nonneg(c, &v[K_KS]));
    TRY(pos(c, &v[K_LE]));
    TRY(pos(c, &v[K_LR]));
    double le = zm_is_set(v[K_LE].v) ? v[K_LE].v : 0, lr = zm_is_set(v[K_LR].v) ? v[K_LR].v : 0;
    if (le + lr > lwl)
        return bad(c, ZM_ERANGE, zm_is_set(v[K_LR].v) ? &v[K_LR] : &v[K_LE],
                   "entrance_length_m + run_length_m exceed lwl_m (%g m)", lwl);
    TRY(within(c, &v[K_KYY], 0, 1, 0.6, 1));
    TRY(within(c, &v[K_KXX], 0, 1, 0.6, 1));
    TRY(pos(c, &v[K_FB]));
    if (!(v[K_SCREWS].raw == 1 || v[K_SCREWS].raw == 2))
        return bad(c, ZM_ERANGE, &v[K_SCREWS], "must be 1 or 2");
    /* Windage (ISO 15016 quantities). */
    TRY(pos(c, &v[K_AXV]));
    TRY(pos(c, &v[K_AYV]));
    TRY(nonneg(c, &v[K_AOD]));
    if (v[K_AOD].v > v[K_AYV].v)
        return bad(c, ZM_ERANGE, &v[K_AOD], "exceeds lateral_area_m2 (%g m2)", v[K_AYV].v);
    if (!(fabs(v[K_CMC].v) < 0.5 * loa))
        return bad(c, ZM_ERANGE, &v[K_CMC], "must lie within loa_m/2 of midship (%g m)", 0.5 * loa);
    TRY(pos(c, &v[K_HC]));
    TRY(pos(c, &v[K_HBR]));
    if (v[K_HC].v >= v[K_HBR].v)
        return bad(c, ZM_ERANGE, &v[K_HC], "must lie below bridge_height_m (%g m)", v[K_HBR].v);
    TRY(within(c, &v[K_BTYPE], 1, 0, ZM_BLENDERMANN_TYPES, 0));
    TRY(pos(c, &v[K_ZREF]));
    zm_table *wind;
    TRY(load_table(c, ship, &v[K_WINDTAB], T_WIND, &wind));

    /* Possible but implausible. */
    if (cb < 0.35 || cb > 0.9)
        warnv(c, &v[K_DISP], "C_B = V/(Lwl B T) = %.3f is outside the usual 0.35-0.90", cb);
    if (lpp / b < 4 || lpp / b > 9)
        warnv(c, &v[K_BEAM], "L/B = %.2f is outside the usual 4-9", lpp / b);
    if (v[K_CWP].v < cb)
        warnv(c, &v[K_CWP], "below C_B = %.3f", cb);
    if (zm_is_set(v[K_GM].v) && !(v[K_GM].v > 0))
        warnv(c, &v[K_GM], "GM %g m <= 0: the ship is unstable and seakeeping will refuse it",
              v[K_GM].v);

    store_condition(v, cs, wind, out);
    return ZM_OK;
}

static int resolve_default(ctx *c, zm_ship *ship)
{
    const val *v = &c->sv[K_DEFCOND];
    ship->default_condition = 0;
    if (!v->text)
        return ZM_OK;
    for (int i = 0; i < ship->ncond; i++)
        if (strcmp(ship->cond[i].name, v->text) == 0) {
            ship->default_condition = i;
            return ZM_OK;
        }
    char list[300] = "";
    size_t len = 0;
    for (int i = 0; i < ship->ncond && len < sizeof list; i++)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", i ? ", " : "",
                                ship->cond[i].name);
    return bad(c, ZM_EPARSE, v, "no [condition %s] (conditions: %s)", v->text, list);
}

static int resolve_propeller(ctx *c, zm_ship *ship)
{
    val v[K_COUNT];
    const zm_condition *dc = &ship->cond[ship->default_condition];
    double lpp = dc->hull.lpp_m;
    for (int k = K_D; k <= K_Z; k++)
        TRY(get(c, NULL, k, 1, 0, &v[k]));
    TRY(pos(c, &v[K_D]));
    TRY(pos(c, &v[K_PD]));
    TRY(pos(c, &v[K_EAR]));
    if (v[K_Z].raw < 2)
        return bad(c, ZM_ERANGE, &v[K_Z], "a propeller has at least 2 blades");
    double d = v[K_D].v;
    TRY(get(c, NULL, K_PX, 0, -0.48 * lpp, &v[K_PX]));
    TRY(get(c, NULL, K_SHAFT, 0, 0.55 * d, &v[K_SHAFT])); /* tip clearance 0.05 D */
    TRY(get(c, NULL, K_KTKQ, 0, UNSET, &v[K_KTKQ]));
    TRY(get(c, NULL, K_W, 0, UNSET, &v[K_W]));
    TRY(get(c, NULL, K_T, 0, UNSET, &v[K_T]));
    TRY(get(c, NULL, K_ETAR, 0, UNSET, &v[K_ETAR]));
    if (!(fabs(v[K_PX].v) < 0.6 * lpp))
        return bad(c, ZM_ERANGE, &v[K_PX], "must lie within the hull (|x| < 0.6 lpp_m = %g m)",
                   0.6 * lpp);
    TRY(pos(c, &v[K_SHAFT]));
    /* V_A = V (1 - w) and T (1 - t) must stay positive. */
    TRY(within(c, &v[K_W], -1, 1, 1, 1));
    TRY(within(c, &v[K_T], -1, 1, 1, 1));
    TRY(pos(c, &v[K_ETAR]));
    zm_table *ktkq;
    TRY(load_table(c, ship, &v[K_KTKQ], T_KTKQ, &ktkq));
    if (v[K_PX].v > 0)
        warnv(c, &v[K_PX], "the propeller is forward of midship");
    if (v[K_SHAFT].v < 0.5 * d)
        warnv(c, &v[K_SHAFT], "the propeller tip reaches below the keel");
    for (int i = 0; i < ship->ncond; i++)
        if (v[K_SHAFT].v + 0.5 * d > ship->cond[i].hull.draught_aft_m)
            warnv(c, &v[K_SHAFT], "propeller tip above the waterline at rest in condition '%s'",
                  ship->cond[i].name);

    zm_propeller *p = &ship->propeller;
    p->diameter_m = d;
    p->pitch_ratio = v[K_PD].v;
    p->area_ratio = v[K_EAR].v;
    p->blades = (int)v[K_Z].raw;
    p->x_m = v[K_PX].v;
    p->shaft_height_m = v[K_SHAFT].v;
    p->kt_kq = ktkq;
    ship->interaction.wake = v[K_W].v;
    ship->interaction.thrust_deduction = v[K_T].v;
    ship->interaction.eta_r = v[K_ETAR].v;
    return ZM_OK;
}

static int resolve_rudder(ctx *c, zm_ship *ship)
{
    val v[K_COUNT];
    double lpp = ship->cond[ship->default_condition].hull.lpp_m;
    if (!c->single[S_RUDDER]) {
        ship->missing |= ZM_SHIP_NO_RUDDER;
        goto derivatives;
    }
    TRY(get(c, NULL, K_AR, 1, 0, &v[K_AR]));
    TRY(get(c, NULL, K_HR, 1, 0, &v[K_HR]));
    TRY(get(c, NULL, K_RX, 0, UNSET, &v[K_RX])); /* ZM_UNSET = -0.5 Lpp (manoeuvring.h) */
    TRY(get(c, NULL, K_DMAX, 0, 35, &v[K_DMAX]));
    for (int k = K_TR; k <= K_LRR; k++)
        TRY(get(c, NULL, k, 0, UNSET, &v[k]));
    TRY(pos(c, &v[K_AR]));
    TRY(pos(c, &v[K_HR]));
    if (zm_is_set(v[K_RX].v) && !(v[K_RX].v < 0 && v[K_RX].v >= -0.6 * lpp))
        return bad(c, ZM_ERANGE, &v[K_RX],
                   "must lie abaft midship within the hull (-0.6 lpp_m = %g m to 0)", -0.6 * lpp);
    TRY(within(c, &v[K_DMAX], 0, 1, 90, 1));
    /* The physical bounds zm_rudder_check() applies, reported here with the line. */
    TRY(within(c, &v[K_TR], 0, 0, 1, 0));
    TRY(within(c, &v[K_AH], 0, 0, 2, 0));
    TRY(within(c, &v[K_XH], -1, 0, 0, 0));
    TRY(within(c, &v[K_GAMMA], 0, 0, 2, 0));
    TRY(within(c, &v[K_EPS], 0.1, 0, 2, 0));
    TRY(within(c, &v[K_KAPPA], 0, 0, 2, 0));
    TRY(within(c, &v[K_LRR], -2, 0, 0, 0));
    zm_rudder *r = &ship->rudder;
    r->area_m2 = v[K_AR].v;
    r->span_m = v[K_HR].v;
    r->x_m = v[K_RX].v;
    r->max_angle_rad = v[K_DMAX].v;
    r->t_r = v[K_TR].v;
    r->a_h = v[K_AH].v;
    r->x_h_ratio = v[K_XH].v;
    r->gamma_r = v[K_GAMMA].v;
    r->epsilon = v[K_EPS].v;
    r->kappa = v[K_KAPPA].v;
    r->l_r_ratio = v[K_LRR].v;

derivatives:;
    val m[6];
    for (int k = K_XVV; k <= K_NVVV; k++)
        TRY(get(c, NULL, k, 0, UNSET, &m[k - K_XVV]));
    zm_hull_derivatives *hd = &ship->derivatives;
    hd->xvv = m[0].v;
    hd->xvvvv = m[1].v;
    hd->yv = m[2].v;
    hd->yvvv = m[3].v;
    hd->nv = m[4].v;
    hd->nvvv = m[5].v;
    return ZM_OK;
}

static int resolve_engine(ctx *c, zm_ship *ship)
{
    val v[K_COUNT];
    TRY(get(c, NULL, K_MCRP, 1, 0, &v[K_MCRP]));
    TRY(get(c, NULL, K_MCRN, 1, 0, &v[K_MCRN]));
    TRY(get(c, NULL, K_GEAR, 0, 1, &v[K_GEAR]));
    TRY(get(c, NULL, K_ETAS, 0, 0.99, &v[K_ETAS]));
    TRY(get(c, NULL, K_SERV, 0, 85, &v[K_SERV]));
    TRY(get(c, NULL, K_MAXN, 0, 105, &v[K_MAXN])); /* line 3, MAN B&W "Engine load diagram" */
    TRY(get(c, NULL, K_OVN, 0, 107, &v[K_OVN]));
    TRY(get(c, NULL, K_OVP, 0, 110, &v[K_OVP]));
    /* Break points of lines 4, 5 and 8 and the minimum speed: the guides draw
     * them without numbers, so the defaults are engine.c's assumptions. */
    TRY(get(c, NULL, K_CORNER, 0, 95, &v[K_CORNER]));
    TRY(get(c, NULL, K_OVMEP, 0, v[K_OVP].raw, &v[K_OVMEP]));
    TRY(get(c, NULL, K_MINN, 0, 0, &v[K_MINN]));
    TRY(get(c, NULL, K_SFOCTAB, 0, UNSET, &v[K_SFOCTAB]));
    TRY(get(c, NULL, K_SFOC, !v[K_SFOCTAB].text, UNSET, &v[K_SFOC]));
    TRY(get(c, NULL, K_CO2, 0, 3.114, &v[K_CO2])); /* HFO, IMO MEPC.308(73) */
    TRY(pos(c, &v[K_MCRP]));
    TRY(pos(c, &v[K_MCRN]));
    TRY(pos(c, &v[K_GEAR]));
    TRY(within(c, &v[K_ETAS], 0, 1, 1, 0));
    TRY(within(c, &v[K_SERV], 0, 1, 100, 0));
    TRY(pos(c, &v[K_MAXN]));
    if (v[K_OVN].v < v[K_MAXN].v)
        return bad(c, ZM_ERANGE, &v[K_OVN], "below max_rpm_pct (%g)", v[K_MAXN].raw);
    TRY(within(c, &v[K_OVP], 100, 0, INF, 0));
    TRY(within(c, &v[K_CORNER], 0, 1, 100, 0));
    if (v[K_OVMEP].v < 1)
        return bad(c, ZM_ERANGE, &v[K_OVMEP], "must be at least 100");
    TRY(within(c, &v[K_MINN], 0, 0, 100, 1));
    TRY(pos(c, &v[K_SFOC]));
    TRY(pos(c, &v[K_CO2]));
    zm_table *sfoc;
    TRY(load_table(c, ship, &v[K_SFOCTAB], T_SFOC, &sfoc));
    double base = v[K_SFOC].v;
    if (!zm_is_set(base)) { /* the curve's minimum is the GHG-3 curve's minimum */
        base = INF;
        for (int i = 0; i < sfoc->rows; i++)
            base = fmin(base, zm_table_at(sfoc, i, 1) / GHG3_MIN);
    } else if (v[K_SFOC].raw < 150 || v[K_SFOC].raw > 250) {
        warnv(c, &v[K_SFOC], "outside the 150-250 g/kWh of diesel engines");
    }
    zm_engine *e = &ship->engine;
    e->mcr_power_w = v[K_MCRP].v;
    e->mcr_rev_s = v[K_MCRN].v;
    e->gear_ratio = v[K_GEAR].v;
    e->shaft_efficiency = v[K_ETAS].v;
    e->service_power_frac = v[K_SERV].v;
    e->max_rev_frac = v[K_MAXN].v;
    e->overload_rev_frac = v[K_OVN].v;
    e->overload_power_frac = v[K_OVP].v;
    e->torque_corner_rev_frac = v[K_CORNER].v;
    e->overload_mep_frac = v[K_OVMEP].v;
    e->min_rev_frac = v[K_MINN].v;
    e->sfoc_base_kg_j = base;
    e->sfoc = sfoc;
    e->co2_per_fuel = v[K_CO2].v;
    return ZM_OK;
}

/* [seakeeping]: stations, roll data and criterion levels (seakeeping.h);
 * everything optional. */
static int resolve_seakeeping(ctx *c, zm_ship *ship)
{
    val *v = c->sv;
    double lpp = ship->cond[ship->default_condition].hull.lpp_m;
    for (int k = K_WHX; k <= K_PROPL; k++)
        TRY(get(c, NULL, k, 0, UNSET, &v[k]));
    static const char *const sets[] = {"merchant", "naval", "fast"};
    zm_seakeeping_data *d = &ship->seakeeping;
    TRY(pick(c, &v[K_CRIT], sets, 3, 0, &d->criteria_set));
    const int xs[] = {K_WHX, K_SLX};
    for (int i = 0; i < 2; i++)
        if (zm_is_set(v[xs[i]].v) && !(fabs(v[xs[i]].v) <= 0.6 * lpp))
            return bad(c, ZM_ERANGE, &v[xs[i]],
                       "must lie within the hull (|x| <= 0.6 lpp_m = %g m)", 0.6 * lpp);
    TRY(pos(c, &v[K_WHZ]));
    TRY(pos(c, &v[K_TROLL]));
    TRY(within(c, &v[K_MUV], 0, 0, 1, 1));
    for (int k = K_AFPW; k <= K_PROPL; k++) {
        TRY(pos(c, &v[k]));
        if (k >= K_SLAMW)
            TRY(within(c, &v[k], 0, 1, 1, 0)); /* probabilities per wave */
    }
    for (int i = 0; i < ZM_SK_NCRIT; i++) {
        const val *w = &v[K_AFPW + 2 * i], *l = &v[K_AFPW + 2 * i + 1];
        if (zm_is_set(w->v) && !zm_is_set(l->v))
            return bad(c, ZM_EPARSE, w, "needs its limit (%s) too", keys[l->k].name);
        if (zm_is_set(w->v) && w->v > l->v)
            return bad(c, ZM_ERANGE, w, "must not exceed %s (%g)", keys[l->k].name, l->raw);
        d->warning[i] = w->v;
        d->limit[i] = l->v;
    }
    if (zm_is_set(v[K_SLX].v) && v[K_SLX].v < 0)
        warnv(c, &v[K_SLX], "the slamming station is aft of midship");
    d->wheelhouse_x_m = v[K_WHX].v;
    d->wheelhouse_height_m = v[K_WHZ].v;
    d->slamming_x_m = v[K_SLX].v;
    d->roll_period_s = v[K_TROLL].v;
    d->roll_damping_viscous = v[K_MUV].v;
    d->rao_table_path[0] = '\0';
    if (v[K_RAOTAB].text) {
        /* relative to the ship file's folder, as the other tables; read once
         * here so that a bad table is reported with this line */
        const char *t = v[K_RAOTAB].text, *slash = strrchr(c->path, '/');
        int n = t[0] == '/' || !slash
                    ? snprintf(d->rao_table_path, sizeof d->rao_table_path, "%s", t)
                    : snprintf(d->rao_table_path, sizeof d->rao_table_path, "%.*s/%s",
                               (int)(slash - c->path), c->path, t);
        if (n < 0 || (size_t)n >= sizeof d->rao_table_path)
            return bad(c, ZM_EIO, &v[K_RAOTAB], "table path too long");
        zm_error te;
        zm_rao_data rd;
        int rc = zm_rao_file_read(d->rao_table_path, &rd, &te);
        if (rc)
            return bad(c, rc, &v[K_RAOTAB], "%s", te.msg);
        zm_rao_data_free(&rd);
    }
    return ZM_OK;
}

/* [corrections]: ship-specific factors on the calm-water resistance, the
 * wind loads and the wave loads (ship.h), 1 when not given; written by
 * `zermelo audit --calibrate`. */
static int resolve_corrections(ctx *c, zm_ship *ship)
{
    val *v = c->sv;
    const int ks[] = {K_FCALM, K_FWIND, K_FWAVE};
    double *dst[] = {&ship->corrections.calm_resistance, &ship->corrections.wind,
                     &ship->corrections.waves};
    for (int i = 0; i < 3; i++) {
        TRY(get(c, NULL, ks[i], 0, 1.0, &v[ks[i]]));
        TRY(within(c, &v[ks[i]], 0.2, 1, 5.0, 1));
        if (v[ks[i]].v < 0.7 || v[ks[i]].v > 2.0)
            warnv(c, &v[ks[i]], "a correction factor this far from 1 suggests a model or data problem");
        *dst[i] = v[ks[i]].v;
    }
    return ZM_OK;
}

static int resolve(ctx *c, zm_ship *ship)
{
    int blendermann_default = 2;
    TRY(resolve_ship(c, ship, &blendermann_default));
    if (c->ncond == 0)
        return fail(c, ZM_EPARSE, 0, "[condition]", NULL,
                    "no loading condition: add at least one [condition NAME] section");
    for (int i = 0; i < c->ncond; i++)
        TRY(resolve_condition(c, ship, c->cond[i], blendermann_default, &ship->cond[i]));
    ship->ncond = c->ncond;
    TRY(resolve_default(c, ship));
    /* [propeller], [rudder] and [engine] are optional for a ship used only
     * for calm-water resistance; what needs them says so (zm_ship_require). */
    if (c->single[S_PROP])
        TRY(resolve_propeller(c, ship));
    else
        ship->missing |= ZM_SHIP_NO_PROPELLER;
    TRY(resolve_rudder(c, ship));
    if (c->single[S_ENGINE])
        TRY(resolve_engine(c, ship));
    else
        ship->missing |= ZM_SHIP_NO_ENGINE;
    TRY(resolve_seakeeping(c, ship));
    TRY(resolve_corrections(c, ship));
    return ZM_OK;
}

static void free_section(section *s)
{
    if (!s)
        return;
    for (int k = 0; k < K_COUNT; k++)
        free(s->e[k].text);
    free(s);
}

int zm_ship_load(const char *path, zm_ship **out, zm_warnings *warn, zm_error *err)
{
    if (!out)
        return zm_error_set(err, ZM_EINVAL, "zm_ship_load: out must not be NULL");
    *out = NULL;
    if (!path)
        return zm_error_set(err, ZM_EINVAL, "zm_ship_load: path must not be NULL");
    ctx *c = calloc(1, sizeof *c);
    zm_ship *ship = calloc(1, sizeof *ship);
    if (!c || !ship) {
        free(c);
        free(ship);
        return zm_error_set(err, ZM_ENOMEM, "%s: out of memory", path);
    }
    c->path = path;
    c->warn = warn;
    snprintf(ship->path, sizeof ship->path, "%s", path);
    int rc;
    c->fp = fopen(path, "r");
    if (!c->fp) {
        rc = zm_error_set(err, ZM_EIO, "%s: cannot open ship file: %s", path, strerror(errno));
        goto done;
    }
    int irc = ini_parse_stream(read_line, c, on_key, c);
    if (!c->failed && ferror(c->fp))
        fail(c, ZM_EIO, c->lineno, NULL, NULL, "read error: %s", strerror(errno));
    else if (!c->failed && irc == -2)
        fail(c, ZM_ENOMEM, c->lineno, NULL, NULL, "out of memory");
    else if (!c->failed && irc != 0) /* read_line checks the syntax first: not expected */
        fail(c, ZM_EPARSE, irc, NULL, NULL, "syntax error");
    if (!c->failed)
        resolve(c, ship);
    rc = c->failed ? c->e.code : ZM_OK;
    if (rc && err)
        *err = c->e;

done:
    if (c->fp)
        fclose(c->fp);
    free(c->buf);
    for (int i = 0; i < S_COUNT; i++)
        free_section(c->single[i]);
    for (int i = 0; i < c->ncond; i++)
        free_section(c->cond[i]);
    free(c);
    if (rc) {
        zm_ship_destroy(ship);
        return rc;
    }
    *out = ship;
    return ZM_OK;
}
