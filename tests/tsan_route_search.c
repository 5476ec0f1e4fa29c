/* ThreadSanitizer check of the route search's helper threads (route_search.c,
 * the claim-based pool): `make tsan` builds this with -fsanitize=thread and
 * runs it. Criterion's runner cannot start under ThreadSanitizer, hence a
 * program of its own. A synthetic edge (work enough for the helpers to race
 * the searcher; some edges blocked; three settings, fuel + lambda time) is
 * searched with 1, 2 and 3 threads: the costs must agree exactly and
 * ThreadSanitizer must report no race (halt_on_error in the target).
 * SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "zermelo/route_search.h"

static int edge(void *ctx, int thread, int from, int to, double t, int s, zm_edge *e)
{
    (void)ctx;
    (void)thread;
    double x = 0;
    for (int k = 0; k < 2000; k++)
        x += sin(k * 1e-3 + from);
    e->blocked = ((from * 7 + to) % 13) == 0;
    e->t_arrive_s = t + 3600 * (1 + 0.1 * s) + fabs(x) * 1e-9;
    e->fuel_kg = 10.0 / (1 + s);
    return 0;
}

int main(void)
{
    zm_grid g = {40.0, -30.0, 0.5, 0.5, 30, 40};
    double cost[4] = {0};
    for (int th = 1; th <= 3; th++) {
        zm_search_opts o;
        memset(&o, 0, sizeof o);
        o.neighbourhood = 16;
        o.nsettings = 3;
        o.lambda_kg_per_s = 0.01;
        o.threads = th;
        zm_search_result r;
        zm_error err = {0};
        int rc = zm_search_run(&g, 0, g.nlat * g.nlon - 1, 0, &o, edge, NULL, &r, &err);
        if (rc) {
            fprintf(stderr, "tsan_route_search: %d threads: %s\n", th, err.msg);
            return 1;
        }
        cost[th] = r.cost;
        printf("tsan_route_search: %d thread(s): cost %.9f, %d nodes\n", th, r.cost, r.nnodes);
        zm_search_result_free(&r);
    }
    if (!(cost[1] == cost[2] && cost[2] == cost[3])) {
        fprintf(stderr, "tsan_route_search: the cost depends on the thread count\n");
        return 1;
    }
    return 0;
}
