/* zermelo resistance: calm-water resistance breakdown at one speed.
 * SPDX-License-Identifier: MIT */
#include <string.h>

#include "cli.h"

static const char *method_name(zm_resistance_method m)
{
    switch (m) {
    case ZM_RES_HOLTROP1984: return "holtrop1984";
    case ZM_RES_HOLTROP1982: return "holtrop1982";
    case ZM_RES_TABLE: return "table";
    }
    return "?";
}

int cmd_resistance(int argc, char **argv)
{
    const char *cmd = "resistance";
    cli_opt o[] = {{"ship", 1, 0, 0, {0}, 0},  {"condition", 1, 0, 0, {0}, 0},
                   {"speed", 1, 0, 0, {0}, 0}, {"json", 0, 0, 0, {0}, 0},
                   {"method", 1, 0, 0, {0}, 0}};
    int n = (int)(sizeof o / sizeof o[0]), help;
    int rc = cli_parse(cmd, argc, argv, o, n, &help);
    if (rc)
        return rc;
    if (help) {
        printf("usage: zermelo resistance --ship FILE [--condition NAME] --speed KN\n"
               "                          [--method holtrop1984|holtrop1982|table] [--json]\n"
               "Calm-water resistance breakdown (Holtrop 1984 or Holtrop & Mennen 1982, or the\n"
               "ship's measured curve), with the form factor and effective power.\n");
        return EXIT_OK;
    }
    if (!o[2].value) {
        fprintf(stderr, "zermelo %s: --speed KN is required\n", cmd);
        return EXIT_USAGE;
    }
    double kn;
    if ((rc = cli_number(cmd, "speed", o[2].value, &kn)))
        return rc;
    if (!(kn > 0) || kn > 60) {
        fprintf(stderr, "zermelo %s: --speed must lie in (0, 60] kn, got %g\n", cmd, kn);
        return EXIT_RANGE;
    }
    zm_ship *ship = NULL;
    int ci;
    if ((rc = cli_load_ship_parts(cmd, o[0].value, o[1].value, 0, &ship, &ci)))
        return rc;
    zm_resistance_method m = ship->resistance_method;
    if (o[4].value) {
        if (strcmp(o[4].value, "holtrop1984") == 0)
            m = ZM_RES_HOLTROP1984;
        else if (strcmp(o[4].value, "holtrop1982") == 0)
            m = ZM_RES_HOLTROP1982;
        else if (strcmp(o[4].value, "table") == 0 && ship->resistance_curve)
            m = ZM_RES_TABLE;
        else {
            fprintf(stderr,
                    "zermelo %s: --method '%s' unknown or not available for this ship "
                    "(holtrop1984, holtrop1982%s)\n",
                    cmd, o[4].value, ship->resistance_curve ? ", table" : "");
            zm_ship_destroy(ship);
            return EXIT_USAGE;
        }
    }
    zm_resistance r;
    zm_error err = {0};
    zm_warnings warn = {0};
    const zm_condition *c = &ship->cond[ci];
    rc = zm_resistance_calm(&c->hull, m, ship->resistance_curve, &ship->water, kn / ZM_KN_PER_MPS,
                            &r, &warn, &err);
    cli_print_warnings(cmd, &warn);
    if (rc) {
        zm_ship_destroy(ship);
        return cli_fail(cmd, rc, &err);
    }
    if (o[3].count) {
        json_w j;
        json_begin(&j, stdout);
        json_obj(&j, NULL);
        json_str(&j, "ship", ship->name);
        json_str(&j, "condition", c->name);
        json_num(&j, "speed_kn", kn, 3);
        json_str(&j, "method", method_name(m));
        json_num(&j, "froude_number", r.froude, 5);
        json_num(&j, "reynolds_number", r.reynolds, 0);
        json_num(&j, "form_factor", r.form_factor, 5);
        json_num(&j, "cf", r.cf, 7);
        json_num(&j, "ca", r.ca, 7);
        json_num(&j, "wetted_surface_m2", r.wetted_surface_m2, 2);
        json_obj(&j, "components_n");
        json_num(&j, "friction", r.friction_n, 1);
        json_num(&j, "appendages", r.appendages_n, 1);
        json_num(&j, "wave", r.wave_n, 1);
        json_num(&j, "bulb", r.bulb_n, 1);
        json_num(&j, "transom", r.transom_n, 1);
        json_num(&j, "correlation", r.correlation_n, 1);
        json_num(&j, "total", r.total_n, 1);
        json_obj_end(&j);
        json_num(&j, "effective_power_kw", r.effective_power_w / 1000, 2);
        json_arr(&j, "warnings");
        for (int i = 0; i < warn.count; i++)
            json_str(&j, NULL, warn.text[i]);
        json_arr_end(&j);
        json_obj_end(&j);
        json_end(&j);
    } else {
        printf("%s, condition %s, %.2f kn, method %s\n", ship->name, c->name, kn, method_name(m));
        printf("  Froude number        %10.4f\n", r.froude);
        printf("  Reynolds number      %10.4g\n", r.reynolds);
        printf("  form factor 1+k1     %10.4f\n", r.form_factor);
        printf("  C_F, C_A             %10.6f %10.6f\n", r.cf, r.ca);
        printf("  wetted surface       %10.1f m2\n", r.wetted_surface_m2);
        printf("  friction R_F(1+k1)   %10.2f kN\n", r.friction_n * r.form_factor / 1000);
        printf("  appendages R_APP     %10.2f kN\n", r.appendages_n / 1000);
        printf("  wave R_W             %10.2f kN\n", r.wave_n / 1000);
        printf("  bulb R_B             %10.3f kN\n", r.bulb_n / 1000);
        printf("  transom R_TR         %10.2f kN\n", r.transom_n / 1000);
        printf("  correlation R_A      %10.2f kN\n", r.correlation_n / 1000);
        printf("  total R_T            %10.2f kN\n", r.total_n / 1000);
        printf("  effective power P_E  %10.0f kW\n", r.effective_power_w / 1000);
    }
    zm_ship_destroy(ship);
    return EXIT_OK;
}
