/* run_prescribed.c — <run><prescribed> and its SUMO route file
 * (run_prescribed.h).  Invariant: every vehicle is checked (vType known,
 * lane on the deck, numbers in range) before the run builds anything. */
#define _POSIX_C_SOURCE 200809L
#include "run_prescribed.h"

#include <math.h>
#include <stdlib.h>

#include "bridge.h"

/* One vehicle of the study (sumo 0) or of the route file (sumo 1). */
static int add_prescribed(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *v, int sumo,
                          size_t n_lanes, run_class_fn class_of, void *ud, btw_prescribed *p,
                          int *cls) {
  const char *vt = NULL;
  long lane = 0;
  int rc;
  if ((rc = btw_cfg_string(ctx, cfg, v, sumo ? "type" : "vtype", NULL, &vt)) ||
      (rc = btw_cfg_long(ctx, cfg, v, sumo ? "departLane" : "lane", 0, 0, BTW_DECK_MAX_LANES - 1, &lane)) ||
      (rc = btw_cfg_double(ctx, cfg, v, sumo ? "departPos" : "front", sumo ? 0 : NAN, -1e9, 1e9, &p->front_m)) ||
      (rc = btw_cfg_double(ctx, cfg, v, "depart", 0, 0, 1e7, &p->depart_s)) ||
      (rc = btw_cfg_double(ctx, cfg, v, sumo ? "departSpeed" : "speed", sumo ? 0 : NAN, 0, 100, &p->speed)))
    return rc;
  if (!sumo && (rc = btw_cfg_double(ctx, cfg, v, "accel", 0, -20, 20, &p->accel))) return rc;
  if (!vt) return btw_cfg_fail(ctx, cfg, v, "has no attribute '%s': expected a vType id", sumo ? "type" : "vtype");
  if (!isfinite(p->front_m) || !isfinite(p->speed))
    return btw_cfg_fail(ctx, cfg, v, "needs attributes 'front' and 'speed'");
  if (lane >= (long)n_lanes) return btw_cfg_fail(ctx, cfg, v, "lane %ld: the deck has %zu lane(s)", lane, n_lanes);
  if ((rc = class_of(ud, vt, cfg, v, cls, &p->ref_from_front))) return rc;
  p->lane = (int)lane;
  return 0;
}

int run_prescribed_read(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *pr,
                        size_t n_lanes, run_class_fn class_of, void *ud, double *deck_start,
                        btw_prescribed **pv_out, int **cls_out, size_t *n_out) {
  *pv_out = NULL, *cls_out = NULL, *n_out = 0;
  int rc;
  if ((rc = btw_cfg_double(ctx, cfg, pr, "deckStart", 0, -1e9, 1e9, deck_start))) return rc;
  btw_config *routes = NULL;
  if (btw_cfg_has(pr, "routes")) {
    char *path = NULL;
    if ((rc = btw_cfg_file(ctx, cfg, pr, "routes", &path))) return rc;
    rc = btw_config_read_plain(ctx, path, "SUMO route file", &routes);
    btw_free(path);
    if (rc) return rc;
  }
  size_t n = 0, k = 0;
  for (const btw_cfg_node *v = btw_cfg_child(pr, "vehicle"); v; v = btw_cfg_next(v, "vehicle")) n++;
  const btw_cfg_node *rr = routes ? btw_config_root(routes) : NULL;
  for (const btw_cfg_node *v = rr ? btw_cfg_child(rr, "vehicle") : NULL; v; v = btw_cfg_next(v, "vehicle")) n++;
  btw_prescribed *pv = NULL;
  int *cls = NULL;
  if (n == 0) rc = btw_cfg_fail(ctx, cfg, pr, "names no vehicle (<vehicle> elements or a routes file with some)");
  if (!rc && (!(pv = btw_calloc(ctx, n, sizeof *pv)) || !(cls = btw_calloc(ctx, n, sizeof *cls))))
    rc = BTW_ENOMEM;
  for (const btw_cfg_node *v = btw_cfg_child(pr, "vehicle"); !rc && v; v = btw_cfg_next(v, "vehicle"), k++)
    rc = add_prescribed(ctx, cfg, v, 0, n_lanes, class_of, ud, &pv[k], &cls[k]);
  for (const btw_cfg_node *v = rr ? btw_cfg_child(rr, "vehicle") : NULL; !rc && v; v = btw_cfg_next(v, "vehicle"), k++)
    rc = add_prescribed(ctx, routes, v, 1, n_lanes, class_of, ud, &pv[k], &cls[k]);
  btw_config_destroy(routes);
  if (rc) {
    btw_free(pv), btw_free(cls);
    return rc;
  }
  for (size_t i = 0; i < n; i++) pv[i].id = (int)i;
  *pv_out = pv, *cls_out = cls, *n_out = n;
  return 0;
}
