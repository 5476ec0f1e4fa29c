/* Ship files for calm-water resistance alone: [propeller], [rudder] and
 * [engine] may be left out; what needs them (speed solver, response model)
 * refuses the ship, naming the file and the sections.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* ships/holtrop-mennen-1982.ship with the sections from 'from' up to (not
 * including) 'to' removed, written to a temporary file. */
static void without(const char *from, const char *to, char *path, size_t n)
{
    FILE *in = fopen(ZM_SOURCE_DIR "/ships/holtrop-mennen-1982.ship", "r");
    cr_assert(in);
    static char text[65536];
    size_t len = fread(text, 1, sizeof text - 1, in);
    fclose(in);
    text[len] = '\0';
    char *a = strstr(text, from), *b = strstr(text, to);
    cr_assert(a && b && b > a, "%s .. %s", from, to);
    memmove(a, b, strlen(b) + 1);
    snprintf(path, n, "/tmp/zm-parts-XXXXXX");
    int fd = mkstemp(path);
    cr_assert(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
}

Test(ship_parts, sections_optional_and_required)
{
    const struct {
        const char *from, *to;
        unsigned missing;
        const char *names;
    } c[] = {
        {"\n[propeller]", "\n[rudder]", ZM_SHIP_NO_PROPELLER, "no [propeller] section"},
        {"\n[rudder]", "\n[engine]", ZM_SHIP_NO_RUDDER, "no [rudder] section"},
        {"\n[engine]", "\n[seakeeping]", ZM_SHIP_NO_ENGINE, "no [engine] section"},
        {"\n[propeller]", "\n[seakeeping]", ZM_SHIP_PROPULSION,
         "no [propeller], [rudder], [engine] sections"},
    };
    for (int i = 0; i < 4; i++) {
        char path[64];
        without(c[i].from, c[i].to, path, sizeof path);
        zm_ship *s = NULL;
        zm_error err = {0};
        cr_assert_eq(zm_ship_load(path, &s, NULL, &err), ZM_OK, "%s: %s", c[i].from, err.msg);
        cr_assert_eq(s->missing, c[i].missing);
        cr_assert_eq(zm_ship_require(s, 0, NULL, &err), ZM_OK);
        cr_assert_eq(zm_ship_require(s, ZM_SHIP_PROPULSION, "speed", &err), ZM_EINVAL);
        cr_assert(strstr(err.msg, c[i].names) && strstr(err.msg, path) &&
                      strstr(err.msg, "needed by speed"),
                  "%s", err.msg);
        /* The library refuses it too, not only the command line. */
        zm_speed_request q;
        memset(&q, 0, sizeof q);
        q.ship = s;
        q.engine.mode = ZM_MODE_POWER;
        q.engine.value = 20e6;
        zm_speed_result r;
        memset(&r, 0, sizeof r);
        cr_assert_eq(zm_speed_solve(&q, &r, &err), ZM_EINVAL);
        cr_assert(strstr(err.msg, c[i].names), "%s", err.msg);
        /* Calm-water resistance works. */
        zm_resistance res;
        cr_assert_eq(zm_resistance_calm(&s->cond[0].hull, s->resistance_method,
                                        s->resistance_curve, &s->water, 12.0, &res, NULL, &err),
                     ZM_OK, "%s", err.msg);
        zm_ship_destroy(s);
        unlink(path);
    }
    /* A complete file: nothing missing. */
    zm_ship *s = load_ship("holtrop-mennen-1982.ship");
    cr_assert_eq(s->missing, 0u);
    zm_error err = {0};
    cr_assert_eq(zm_ship_require(s, ZM_SHIP_PROPULSION, "speed", &err), ZM_OK);
    zm_ship_destroy(s);
}
