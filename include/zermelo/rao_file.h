/* RAO table files: transfer functions of heave, pitch and roll from strip
 * theory or a panel code as CSV, one row per frequency and heading, columns
 * found by name: omega_rad_s (wave frequency), heading_deg (0 = head .. 180
 * = following; symmetric ship), heave_m_m, heave_phase_deg, pitch_deg_m,
 * pitch_phase_deg, roll_deg_m. Rows grouped by heading in increasing order
 * from 0 to 180, each group with the same increasing frequencies. Read into
 * plain arrays in SI; the physics builds its table from them
 * (zm_rao_table_create, seakeeping.h).
 * Layer: formats
 * SPDX-License-Identifier: MIT */
#ifndef ZERMELO_RAO_FILE_H
#define ZERMELO_RAO_FILE_H

#include "zermelo/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A table's numbers in SI: nfreq frequencies [rad/s], nhead headings [rad]
 * (0 head .. pi following), and per point r = ih nfreq + i the heave
 * amplitude [m/m] and phase [rad], pitch amplitude [rad/m] and phase [rad],
 * roll amplitude [rad/m]. One allocation (zm_rao_data_free). */
typedef struct zm_rao_data {
    int nfreq, nhead;
    double *omega, *heading_rad;
    double *heave_m_m, *heave_phase_rad, *pitch_rad_m, *pitch_phase_rad, *roll_rad_m;
} zm_rao_data;

/* Reads and checks an RAO table file (columns, grouping, numbers). Errors
 * (ZM_EIO, ZM_EPARSE, ZM_ENOMEM) name the file, line and item; *out is
 * empty then. */
int zm_rao_file_read(const char *path, zm_rao_data *out, zm_error *err);

void zm_rao_data_free(zm_rao_data *d); /* NULL-safe; leaves d empty */

#ifdef __cplusplus
}
#endif
#endif
