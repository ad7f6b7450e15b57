/* fuzz_prescribed.c — the prescribed traffic of `btwsim run`: <run>
 * <prescribed> of a study and the SUMO route file its `routes` names
 * (src/app/run_prescribed.c).
 *
 * Input: the study, then a line "%%", then the route file, written as
 * study.xml and routes.rou.xml side by side (so routes="routes.rou.xml"
 * finds it; a study may name any other path, which does not exist).  The
 * study is parsed without the schema (a superset of what `btwsim run`
 * passes on); the vTypes heavy_truck, light_truck and sedan exist, with
 * classes 0, 1, 2, on a deck of two lanes.  Vehicles read must lie in the
 * ranges the parser promises.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "fuzz_util.h"
#include "run_prescribed.h"

static int class_of(void *ud, const char *vtype, const btw_config *cfg, const btw_cfg_node *where,
                    int *cls, double *ref) {
  btw_ctx *ctx = ud;
  static const char *const known[] = {"heavy_truck", "light_truck", "sedan"};
  for (int i = 0; i < 3; i++)
    if (!strcmp(vtype, known[i])) {
      *cls = i;
      *ref = 2.0 + i;
      return 0;
    }
  return btw_cfg_fail(ctx, cfg, where, "vType '%s' is not in the vType file", vtype);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const uint8_t *part[2];
  size_t len[2];
  size_t n = fuzz_split(data, size, "\n%%\n", part, len, 2);
  const char *study = fuzz_file("study.xml", part[0], len[0]);
  fuzz_file("routes.rou.xml", n > 1 ? part[1] : data, n > 1 ? len[1] : 0);
  btw_ctx ctx;
  fuzz_ctx(&ctx);
  btw_config *cfg = NULL;
  int rc = btw_config_read_plain(&ctx, study, "study file", &cfg);
  fuzz_check(&ctx, rc, "btw_config_read_plain");
  if (rc) return 0;
  const btw_cfg_node *pr = btw_cfg_child(btw_cfg_child(btw_config_root(cfg), "run"), "prescribed");
  if (pr) {
    double deck_start = NAN;
    btw_prescribed *pv = NULL;
    int *cls = NULL;
    size_t nv = 0;
    rc = run_prescribed_read(&ctx, cfg, pr, 2, class_of, &ctx, &deck_start, &pv, &cls, &nv);
    fuzz_check(&ctx, rc, "run_prescribed_read");
    if (rc && (pv || cls || nv)) abort();
    if (!rc && (!(fabs(deck_start) <= 1e9) || nv == 0)) abort();
    for (size_t i = 0; i < nv; i++) {
      const btw_prescribed *p = &pv[i];
      if (p->id != (int)i || p->lane < 0 || p->lane > 1 || cls[i] < 0 || cls[i] > 2 ||
          !(fabs(p->front_m) <= 1e9) || !(p->depart_s >= 0 && p->depart_s <= 1e7) ||
          !(p->speed >= 0 && p->speed <= 100) || !(fabs(p->accel) <= 20) || p->ref_from_front != 2.0 + cls[i]) {
        fprintf(stderr, "fuzz: vehicle %zu out of range\n", i);
        abort();
      }
    }
    btw_free(pv), btw_free(cls);
  }
  btw_config_destroy(cfg);
  return 0;
}
