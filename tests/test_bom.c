/* Text files that start with a UTF-8 byte-order mark (as Windows editors and
 * spreadsheets save them) read as without one: ship-file tables, RAO tables,
 * track CSV and GPX, ship files.
 * SPDX-License-Identifier: MIT */
#include <criterion/criterion.h>
#include "helpers.h"
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#define BOM "\xEF\xBB\xBF"

static char dir[64];

static void setup(void)
{
    temp_dir_make(dir, sizeof dir, "bom");
}

static void teardown(void)
{
    cr_assert_eq(temp_dir_remove(dir), 0);
}

static const char *put(const char *name, const char *text)
{
    static char path[4][160];
    static int k;
    char *p = path[k++ % 4];
    snprintf(p, 160, "%s/%s", dir, name);
    write_text(p, text);
    return p;
}

TestSuite(bom, .init = setup, .fini = teardown);

Test(bom, ship_table_csv)
{
    const char *want[] = {"j", "kt"};
    zm_table *t = NULL;
    zm_error err = {0};
    const char *p = put("t.csv", BOM "j,kt\n0.0,0.45\n0.5,0.25\n1.0,0.02\n");
    cr_assert_eq(zm_table_load_csv(p, want, 2, &t, &err), ZM_OK, "%s", err.msg);
    cr_assert_eq(t->rows, 3);
    zm_table_destroy(t);
}

Test(bom, rao_table)
{
    char text[4096] = BOM "heading_deg,omega_rad_s,heave_m_m,heave_phase_deg,pitch_deg_m,"
                          "pitch_phase_deg,roll_deg_m\n";
    for (int h = 0; h <= 180; h += 90)
        for (int i = 0; i < 3; i++) {
            char row[128];
            snprintf(row, sizeof row, "%d,%.2f,1,0,0.5,0,0.1\n", h, 0.3 + 0.2 * i);
            strcat(text, row);
        }
    const char *p = put("rao.csv", text);
    zm_rao_table *t = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_rao_table_load(p, &t, &err), ZM_OK, "%s", err.msg);
    zm_rao_table_destroy(t);
}

Test(bom, track_csv_and_gpx)
{
    const char *csv = put("t.csv", BOM "time,lat,lon\n2026-01-10T00:00Z,42,-28\n"
                                       "2026-01-10T06:00Z,42,-27\n");
    const char *gpx = put("t.gpx", BOM "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\"><trk><trkseg>"
                                       "<trkpt lat=\"42\" lon=\"-28\"><time>2026-01-10T00:00:00Z"
                                       "</time></trkpt><trkpt lat=\"42\" lon=\"-27\"><time>"
                                       "2026-01-10T06:00:00Z</time></trkpt></trkseg></trk></gpx>\n");
    const char *paths[] = {csv, gpx};
    for (int i = 0; i < 2; i++) {
        zm_track t;
        memset(&t, 0, sizeof t);
        zm_error err = {0};
        cr_assert_eq(zm_track_read(paths[i], NULL, &t, NULL, &err), ZM_OK, "%s: %s", paths[i],
                     err.msg);
        cr_assert_eq(t.npoints, 2, "%s", paths[i]);
        zm_track_free(&t);
    }
}

Test(bom, ship_file)
{
    FILE *in = fopen(ZM_SOURCE_DIR "/ships/bulker-185.ship", "r");
    cr_assert(in);
    static char text[65536] = BOM;
    size_t n = fread(text + 3, 1, sizeof text - 4, in);
    fclose(in);
    text[n + 3] = '\0';
    const char *p = put("s.ship", text);
    zm_ship *s = NULL;
    zm_error err = {0};
    cr_assert_eq(zm_ship_load(p, &s, NULL, &err), ZM_OK, "%s", err.msg);
    zm_ship_destroy(s);
}
