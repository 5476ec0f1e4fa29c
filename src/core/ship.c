/* The ship description's own small functions (zermelo/ship.h): which
 * sections a ship has, its loading conditions by name, freeing it.
 * SPDX-License-Identifier: MIT */
#include "zermelo/ship.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TABLES ((int)(sizeof((zm_ship *)0)->owned_tables / sizeof(zm_table *)))

int zm_ship_require(const zm_ship *ship, unsigned parts, const char *what, zm_error *err)
{
    if (!ship)
        return zm_error_set(err, ZM_EINVAL, "no ship given");
    unsigned m = ship->missing & parts;
    if (!m)
        return ZM_OK;
    static const char *const name[3] = {"[propeller]", "[rudder]", "[engine]"};
    char list[64] = "";
    size_t len = 0;
    int k = 0;
    for (int i = 0; i < 3; i++)
        if (m & (1u << i))
            len +=
                (size_t)snprintf(list + len, sizeof list - len, "%s%s", k++ ? ", " : "", name[i]);
    return zm_error_set(err, ZM_EINVAL,
                        "%s: no %s section%s%s%s (the file has only what calm-water "
                        "resistance needs)",
                        ship->path[0] ? ship->path : "ship", list, k > 1 ? "s" : "",
                        what ? ": needed by " : "", what ? what : "");
}

void zm_ship_destroy(zm_ship *ship)
{
    if (!ship)
        return;
    for (int i = 0; i < MAX_TABLES; i++)
        zm_table_destroy(ship->owned_tables[i]);
    free(ship);
}

int zm_ship_find_condition(const zm_ship *ship, const char *name, int *index, zm_error *err)
{
    if (!ship || !index)
        return zm_error_set(err, ZM_EINVAL,
                            "zm_ship_find_condition: ship and index must not be NULL");
    if (!name) {
        *index = ship->default_condition;
        return ZM_OK;
    }
    for (int i = 0; i < ship->ncond; i++)
        if (strcmp(ship->cond[i].name, name) == 0) {
            *index = i;
            return ZM_OK;
        }
    char list[300] = "";
    size_t len = 0;
    for (int i = 0; i < ship->ncond && len < sizeof list; i++)
        len += (size_t)snprintf(list + len, sizeof list - len, "%s'%s'", i ? ", " : "",
                                ship->cond[i].name);
    return zm_error_set(err, ZM_EINVAL, "%s: no loading condition '%s' (conditions: %s)",
                        ship->path, name, ship->ncond ? list : "none");
}
