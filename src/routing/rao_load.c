/* An RAO table file read (formats) and built into the physics' table: the
 * one place that joins the two (zermelo/rao_load.h).
 * SPDX-License-Identifier: MIT */
#include "zermelo/rao_load.h"

#include <stddef.h>

#include "zermelo/rao_file.h"

int zm_rao_table_load(const char *path, zm_rao_table **out, zm_error *err)
{
    *out = NULL;
    zm_rao_data d;
    int rc = zm_rao_file_read(path, &d, err);
    if (rc != ZM_OK)
        return rc;
    zm_error e2 = {0};
    rc = zm_rao_table_create(d.nfreq, d.nhead, d.omega, d.heading_rad, d.heave_m_m,
                             d.heave_phase_rad, d.pitch_rad_m, d.pitch_phase_rad, d.roll_rad_m, out,
                             &e2);
    if (rc != ZM_OK) /* a value the table cannot take: the file's fault */
        rc = zm_error_set(err, rc == ZM_ENOMEM ? ZM_ENOMEM : ZM_EPARSE, "%s: %s", path, e2.msg);
    zm_rao_data_free(&d);
    return rc;
}
