/* fuzz_study.c — the study XML with --set overrides (src/config), and the
 * section readers that take their values from it.
 *
 * Input: the study file, then any number of "\n--set " each followed by one
 * override (element.attribute=value, up to the next separator), as the
 * command line gives them.  The study is loaded and validated against the
 * shipped schema (btw_config_load, as every command does); a valid one is
 * dumped (the provenance header) and read by the <traffic>, <road>,
 * <comfort> and <wind> readers, which do their own range checks.  Paths in
 * it resolve in the private folder, where nothing else exists.  The XSD
 * is compiled once per process (fuzz_schemas), as a sweep lends its
 * context a cache; every input still has its own context.
 */
#include <string.h>

#include "comfort.h"
#include "config.h"
#include "fuzz_util.h"
#include "road.h"
#include "traffic.h"
#include "wind.h"

#define MAX_SETS 16

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const uint8_t *part[MAX_SETS + 1];
  size_t len[MAX_SETS + 1];
  size_t n = fuzz_split(data, size, "\n--set ", part, len, MAX_SETS + 1);
  char *sets[MAX_SETS];
  const char *csets[MAX_SETS];
  size_t n_sets = 0;
  for (size_t i = 1; i < n; i++) {
    size_t l = len[i];
    if (l && part[i][l - 1] == '\n') l--;
    if (!(sets[n_sets] = malloc(l + 1))) abort();
    memcpy(sets[n_sets], part[i], l);
    sets[n_sets][l] = '\0';
    csets[n_sets] = sets[n_sets];
    n_sets++;
  }
  const char *path = fuzz_file("study.xml", part[0], len[0]);
  btw_ctx ctx;
  fuzz_ctx(&ctx);
  fuzz_schemas(&ctx); /* a fresh context, the XSD compiled once (fuzz_util.c: why that is safe) */
  btw_config *cfg = NULL;
  int rc = btw_config_load(&ctx, path, csets, n_sets, NULL, &cfg);
  fuzz_check(&ctx, rc, "btw_config_load");
  if (!rc) {
    btw_free(btw_config_dump(&ctx, cfg));
    const btw_cfg_node *root = btw_config_root(cfg);
    btw_traffic_config tc;
    rc = btw_traffic_config_read(&ctx, cfg, btw_cfg_child(root, "traffic"), &tc);
    fuzz_check(&ctx, rc, "btw_traffic_config_read");
    btw_traffic_config_clear(&tc); /* also after a failure: what was read so far */
    btw_road_params rp;
    rc = btw_road_params_from_config(&ctx, cfg, btw_cfg_child(root, "road"), &rp);
    fuzz_check(&ctx, rc, "btw_road_params_from_config");
    btw_comfort_params cp;
    rc = btw_comfort_params_from_config(&ctx, (const struct btw_config *)cfg,
                                        (const struct btw_cfg_node *)btw_cfg_child(root, "comfort"),
                                        100.0, &cp);
    fuzz_check(&ctx, rc, "btw_comfort_params_from_config");
    btw_wind_params wp;
    rc = btw_wind_params_from_config(&ctx, cfg, btw_cfg_child(root, "wind"), 1000.0, &wp);
    fuzz_check(&ctx, rc, "btw_wind_params_from_config");
  }
  btw_config_destroy(cfg);
  for (size_t i = 0; i < n_sets; i++) free(sets[i]);
  fuzz_schemas_check();
  return 0;
}
