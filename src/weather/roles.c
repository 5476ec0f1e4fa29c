/* The short names of the field roles ("hs", "t1", ..., "current_v"): one
 * table for the forecast container, the file readers and the command line
 * (zm_field_role_name, zm_field_role_parse in forecast.h).
 * SPDX-License-Identifier: MIT */
#include <string.h>

#include "zermelo/forecast.h"

static const char *const role_names[ZM_ROLE_COUNT] = {
    [ZM_ROLE_HS] = "hs",
    [ZM_ROLE_T1] = "t1",
    [ZM_ROLE_TM10] = "tm10",
    [ZM_ROLE_TM02] = "tm02",
    [ZM_ROLE_TP] = "tp",
    [ZM_ROLE_WAVE_FROM] = "wave_from",
    [ZM_ROLE_WIND_U] = "wind_u",
    [ZM_ROLE_WIND_V] = "wind_v",
    [ZM_ROLE_CURRENT_U] = "current_u",
    [ZM_ROLE_CURRENT_V] = "current_v",
};

const char *zm_field_role_name(zm_field_role role)
{
    if ((int)role < 0 || role >= ZM_ROLE_COUNT)
        return NULL;
    return role_names[role];
}

int zm_field_role_parse(const char *name)
{
    if (!name)
        return -1;
    for (int r = 0; r < ZM_ROLE_COUNT; r++)
        if (strcmp(name, role_names[r]) == 0)
            return r;
    return -1;
}
