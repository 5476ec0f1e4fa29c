/* The user's names for forecast variables: "--var ROLE=NAME" options and a
 * small file of "ROLE = NAME" lines ("--vars FILE"), shared by every command
 * that opens forecasts.
 * SPDX-License-Identifier: MIT */
#include <errno.h>
#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* One "ROLE=NAME" pair (whitespace around both ignored); where names the
 * source for messages ("option '--var'" or "vars.ini:3"). */
static int add_pair(const char *cmd, const char *where, const char *text, zm_var_override *ov,
                    int max, int *nov)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", text);
    char *eq = strchr(buf, '=');
    if (!eq) {
        fprintf(stderr, "zermelo %s: %s: expected ROLE=NAME, got '%s'\n", cmd, where, text);
        return EXIT_USAGE;
    }
    *eq = '\0';
    char *role = buf, *name = eq + 1;
    while (isspace((unsigned char)*role))
        role++;
    for (char *e = role + strlen(role); e > role && isspace((unsigned char)e[-1]);)
        *--e = '\0';
    while (isspace((unsigned char)*name))
        name++;
    for (char *e = name + strlen(name); e > name && isspace((unsigned char)e[-1]);)
        *--e = '\0';
    int r = zm_field_role_parse(role);
    if (r < 0) {
        fprintf(stderr,
                "zermelo %s: %s: unknown role '%s' (roles: hs, t1, tm10, tm02, tp, wave_from, "
                "wind_u, wind_v, current_u, current_v)\n",
                cmd, where, role);
        return EXIT_USAGE;
    }
    if (!*name || strlen(name) >= sizeof ov[0].name) {
        fprintf(stderr, "zermelo %s: %s: variable name empty or too long in '%s'\n", cmd, where,
                text);
        return EXIT_USAGE;
    }
    for (int k = 0; k < *nov; k++)
        if ((int)ov[k].role == r) {
            fprintf(stderr, "zermelo %s: %s: role '%s' named twice\n", cmd, where, role);
            return EXIT_USAGE;
        }
    if (*nov >= max) {
        fprintf(stderr, "zermelo %s: %s: too many variable names\n", cmd, where);
        return EXIT_USAGE;
    }
    ov[*nov].role = (zm_field_role)r;
    snprintf(ov[*nov].name, sizeof ov[*nov].name, "%s", name);
    (*nov)++;
    return EXIT_OK;
}

int cli_var_overrides(const char *cmd, const cli_opt *var, const cli_opt *vars_file,
                      zm_var_override *ov, int max, int *nov)
{
    *nov = 0;
    int rc;
    for (int k = 0; var && k < var->count; k++)
        if ((rc = add_pair(cmd, "option '--var'", var->values[k], ov, max, nov)))
            return rc;
    if (!vars_file || !vars_file->value)
        return EXIT_OK;
    FILE *f = fopen(vars_file->value, "r");
    if (!f) {
        fprintf(stderr, "zermelo %s: --vars %s: cannot open it: %s\n", cmd, vars_file->value,
                strerror(errno));
        return EXIT_INPUT;
    }
    char line[512], where[320];
    int lineno = 0;
    rc = EXIT_OK;
    while (rc == EXIT_OK && fgets(line, sizeof line, f)) {
        lineno++;
        char *p = line;
        if (lineno == 1 && strncmp(p, "\xEF\xBB\xBF", 3) == 0)
            p += 3; /* a UTF-8 byte-order mark, as some editors write */
        while (isspace((unsigned char)*p))
            p++;
        if (!*p || *p == '#' || *p == ';' || *p == '[')
            continue; /* blank, comment, or an INI section header */
        p[strcspn(p, "\r\n")] = '\0';
        snprintf(where, sizeof where, "%.290s:%d", vars_file->value, lineno);
        rc = add_pair(cmd, where, p, ov, max, nov);
        if (rc == EXIT_USAGE)
            rc = EXIT_INPUT; /* a wrong line in a file is an input-file error */
    }
    fclose(f);
    return rc;
}
