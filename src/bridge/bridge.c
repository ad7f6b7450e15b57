/* bridge.c — a bridge from its XML description: deck geometry, the source
 * of its modes (modal file, FE tables, or a generated FE model), mode
 * selection and damping; and the check of the deck against a SUMO network.
 *
 * A <bridge file="other.xml"> takes every element it does not give itself
 * from the other file (element by element, not attribute by attribute), so a
 * study can say <bridge file="bridges/jinyu.xml"><modes count="20"/></bridge>.
 * Paths are resolved against the file that names them.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_impl.h"

double btw_deck_x(const btw_deck *d, double s) { return s - d->start_m; }

/* ---- SUMO network check ------------------------------------------------- */
/* Read with btw_config_read_plain: the same safe parse as every XML btwsim
 * reads (no DTD, no entities, no network). */
static double lane_length(btw_ctx *ctx, const btw_config *net, const btw_cfg_node *lane, int *ok) {
  const char *v = NULL;
  btw_cfg_string(ctx, net, lane, "length", NULL, &v);
  *ok = 0;
  double len = 0;
  if (v) {
    char *end;
    len = strtod(v, &end);
    *ok = end != v && *end == 0 && isfinite(len) && len > 0;
  }
  return len;
}

/* The first child `name` whose id is `id`. */
static const btw_cfg_node *child_with_id(btw_ctx *ctx, const btw_config *net,
                                         const btw_cfg_node *parent, const char *name,
                                         const char *id) {
  for (const btw_cfg_node *n = btw_cfg_child(parent, name); n; n = btw_cfg_next(n, name)) {
    const char *v = NULL;
    btw_cfg_string(ctx, net, n, "id", NULL, &v);
    if (v && !strcmp(v, id)) return n;
  }
  return NULL;
}

int btw_deck_check_net(btw_ctx *ctx, const btw_deck *d, const char *path) {
  btw_config *net = NULL;
  int rc = btw_config_read_plain(ctx, path, "SUMO network", &net);
  if (rc) return rc;
  const btw_cfg_node *edge = child_with_id(ctx, net, btw_config_root(net), "edge", d->edge);
  if (!edge) {
    rc = btw_fail(ctx, BTW_EINVAL, "%s: no edge '%s' (the bridge deck's edge)", path, d->edge);
    goto done;
  }
  size_t nl = 0;
  for (const btw_cfg_node *n = btw_cfg_child(edge, "lane"); n; n = btw_cfg_next(n, "lane")) nl++;
  if (nl != d->n_lanes) {
    rc = btw_fail(ctx, BTW_EINVAL, "%s: edge '%s' has %zu lanes, the bridge deck has %zu", path,
                  d->edge, nl, d->n_lanes);
    goto done;
  }
  double first = 0;
  char first_id[96] = "";
  for (size_t i = 0; i < d->n_lanes; i++) {
    char want[96];
    snprintf(want, sizeof want, "%s_%zu", d->edge, i);
    const btw_cfg_node *lane = child_with_id(ctx, net, edge, "lane", want);
    if (!lane) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s: edge '%s' has no lane '%s'", path, d->edge, want);
      goto done;
    }
    int ok;
    double len = lane_length(ctx, net, lane, &ok);
    if (!ok) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s: lane '%s' has no valid length attribute", path, want);
      goto done;
    }
    if (i == 0) {
      first = len;
      snprintf(first_id, sizeof first_id, "%s", want);
    } else if (fabs(len - first) > 0.01) {
      rc = btw_fail(ctx, BTW_EINVAL,
                    "%s: lane '%s' is %.2f m long but lane '%s' is %.2f m: the deck's lanes must be "
                    "equally long",
                    path, want, len, first_id, first);
      goto done;
    }
  }
  if (fabs(d->start_m + d->length_m - first) > 0.01) {
    rc = btw_fail(ctx, BTW_EINVAL,
                  "%s: lane '%s' is %.2f m long, but the deck starts at %g m on edge '%s' and is "
                  "%g m long: the deck must end at the edge's end (within 0.01 m)",
                  path, first_id, first, d->start_m, d->edge, d->length_m);
    goto done;
  }
done:
  btw_config_destroy(net);
  return rc;
}

/* ---- the description ------------------------------------------------------ */
typedef struct src {
  const btw_config *cfg;
  const btw_cfg_node *node;
} src;

/* The inline element if present, else the referenced file's. */
static src pick(const btw_config *ci, const btw_cfg_node *ni, const btw_config *cf,
                const btw_cfg_node *nf, const char *name) {
  src s = {ci, ni ? btw_cfg_child(ni, name) : NULL};
  if (!s.node && nf) s.cfg = cf, s.node = btw_cfg_child(nf, name);
  return s;
}

static int read_bool(btw_ctx *ctx, const src *s, const char *attr, int def, int *out) {
  static const char *const ch[] = {"false", "true", "0", "1", NULL};
  int v;
  int rc = btw_cfg_enum(ctx, s->cfg, s->node, attr, ch, def ? 1 : 0, &v);
  *out = v == 1 || v == 3;
  return rc;
}

static int build_import(btw_ctx *ctx, const src *s, btw_modal **out) {
  static const char *const dim_ch[] = {"3", "2", NULL};
  static const char *const len_ch[] = {"m", "cm", "mm", NULL};
  static const double len_m[] = {1, 1e-2, 1e-3};
  static const char *const mass_ch[] = {"kg", "t", NULL};
  static const double mass_kg[] = {1, 1e3};
  btw_import_opts o;
  btw_import_defaults(&o);
  char *fn = NULL, *fm = NULL, *ff = NULL, *axes_copy = NULL;
  double *ids = NULL;
  long *lids = NULL;
  size_t nids = 0;
  int rc, dim = 0, lu = 0, mu = 0;
  if ((rc = btw_cfg_file(ctx, s->cfg, s->node, "nodes", &fn)) ||
      (rc = btw_cfg_file(ctx, s->cfg, s->node, "modes", &fm)) ||
      (rc = btw_cfg_file(ctx, s->cfg, s->node, "frequencies", &ff)) ||
      (rc = btw_cfg_enum(ctx, s->cfg, s->node, "dimensions", dim_ch, 0, &dim)) ||
      (rc = btw_cfg_enum(ctx, s->cfg, s->node, "units", len_ch, 0, &lu)) ||
      (rc = btw_cfg_enum(ctx, s->cfg, s->node, "massUnit", mass_ch, 0, &mu)))
    goto done;
  o.nodes_file = fn, o.modes_file = fm, o.freqs_file = ff;
  o.dimensions = dim ? 2 : 3;
  o.length_unit_m = len_m[lu], o.mass_unit_kg = mass_kg[mu];
  const char *axes = NULL;
  btw_cfg_string(ctx, s->cfg, s->node, "axes", NULL, &axes);
  if (axes) {
    axes_copy = btw_strdup(ctx, axes);
    if (!axes_copy) {
      rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
      goto done;
    }
    int want = o.dimensions, n = 0;
    char *save = NULL;
    for (char *t = strtok_r(axes_copy, " ,", &save); t; t = strtok_r(NULL, " ,", &save), n++)
      if (n < 3) o.axis[n] = t;
    if (n != want) {
      rc = btw_cfg_fail(ctx, s->cfg, s->node,
                        "attribute 'axes' = '%s': %d axes, expected %d (the FE axis feeding %s)",
                        axes, n, want, want == 2 ? "x and z" : "x, y and z");
      goto done;
    }
  }
  if (btw_cfg_has(s->node, "deckNodes")) {
    if ((rc = btw_cfg_list_(ctx, s->cfg, s->node, "deckNodes", &ids, &nids))) goto done;
    lids = btw_malloc(ctx, (nids ? nids : 1) * sizeof *lids);
    if (!lids) {
      rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
      goto done;
    }
    for (size_t i = 0; i < nids; i++) {
      /* range first: converting 1e23 to long is undefined */
      if (!(ids[i] >= 1 && ids[i] <= 1e9 && ids[i] == floor(ids[i]))) {
        rc = btw_cfg_fail(ctx, s->cfg, s->node,
                          "attribute 'deckNodes': entry %zu = %g: expected a node id, a whole "
                          "number in [1, 1e9]",
                          i + 1, ids[i]);
        goto done;
      }
      lids[i] = (long)ids[i];
    }
    o.deck_nodes = lids, o.n_deck = nids;
  }
  if (btw_cfg_has(s->node, "massNormalised") &&
      (rc = read_bool(ctx, s, "massNormalised", 1, &o.mass_normalised)))
    goto done;
  if ((rc = btw_cfg_double(ctx, s->cfg, s->node, "deckY", 0, -1e9, 1e9, &o.deck_y)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "deckZ", 0, -1e9, 1e9, &o.deck_z)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "tolerance", 1e-3, 0, 1e9, &o.tol)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "xOrigin", 0, -1e12, 1e12, &o.x_origin)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "radius", 1, 1e-6, 1e6, &o.radius_m)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "deckMass", 0, 0, 1e9, &o.deck_mass)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "deckMassInertia", 0, 0, 1e12,
                           &o.deck_mass_inertia)) ||
      (rc = read_bool(ctx, s, "rotationsAreSlopes", 0, &o.rotations_are_slopes)))
    goto done;
  rc = btw_modal_import(ctx, &o, out);
  if (rc) btw_fail_prefix(ctx, "%s:%d: <import> ", btw_config_file(s->cfg), btw_cfg_line(s->node));
done:
  btw_free(fn), btw_free(fm), btw_free(ff), btw_free(axes_copy), btw_free(ids), btw_free(lids);
  return rc;
}

static int build_fe(btw_ctx *ctx, const src *gen, int is_cs, const src *fe_opts, btw_modal **out,
                    double *length) {
  static const char *const mass_ch[] = {"consistent", "lumped", NULL};
  static const char *const beam_ch[] = {"euler-bernoulli", "timoshenko", NULL};
  static const char *const solv_ch[] = {"auto", "dense", "sparse", NULL};
  btw_gen_opts o = {0};
  int method = 0;
  long nm = 0;
  int rc;
  if ((rc = btw_cfg_enum(ctx, fe_opts->cfg, fe_opts->node, "mass", mass_ch, 0, &o.mass_kind)) ||
      (rc = btw_cfg_enum(ctx, fe_opts->cfg, fe_opts->node, "beam", beam_ch, 0, &o.timoshenko)) ||
      (rc = btw_cfg_enum(ctx, fe_opts->cfg, fe_opts->node, "solver", solv_ch, 0, &method)) ||
      (rc = btw_cfg_long(ctx, fe_opts->cfg, fe_opts->node, "modes", 50, 1, 100000, &nm)))
    return rc;
  btw_fe *fe = NULL;
  rc = is_cs ? btw_gen_cable_stayed_(ctx, gen->cfg, gen->node, &o, &fe, length)
             : btw_gen_girder_(ctx, gen->cfg, gen->node, &o, &fe, length);
  if (rc) return rc;
  size_t neq = btw_fe_n_equations(fe);
  if ((size_t)nm > neq) nm = (long)neq;
  btw_fe_modes *modes = NULL;
  double t0 = btw_now_s();
  rc = btw_fe_solve(ctx, fe, (size_t)nm, method, &modes);
  if (rc == BTW_ENUMERIC) {
    /* The generator supports every model it builds, so a failed solve means
     * numbers no double-precision model resolves: bad input, not a failure. */
    char why[BTW_MSG_MAX / 2];
    snprintf(why, sizeof why, "%.*s", (int)sizeof why - 1, ctx->message);
    rc = btw_fail(ctx, BTW_EINVAL,
                  "the FE model cannot be solved (%s): the generator supports its models fully, "
                  "so the section values (E, G, A, Iy, Iz, J, mass, massInertia) or the lengths "
                  "are outside what a double-precision model resolves",
                  why);
  }
  if (!rc) {
    btw_info(ctx, "bridge: %zu nodes, %zu equations, %ld modes by the %s solver in %.2f s",
             btw_fe_n_nodes(fe), neq, nm, modes->method == BTW_EIGEN_DENSE ? "dense" : "sparse",
             btw_now_s() - t0);
    rc = btw_fe_modal(ctx, fe, modes, out);
  }
  if (rc) btw_fail_prefix(ctx, "%s:%d: <%s> ", btw_config_file(gen->cfg), btw_cfg_line(gen->node),
                          btw_cfg_name(gen->node));
  btw_fe_modes_destroy(modes);
  btw_fe_destroy(fe);
  return rc;
}

static int apply_selection(btw_ctx *ctx, const src *s, btw_modal *m) {
  if (!s->node) return 0;
  long count = 0;
  double fmax = 0;
  double *lst = NULL;
  size_t nl = 0;
  int rc;
  if ((rc = btw_cfg_long(ctx, s->cfg, s->node, "count", 0, 0, 1000000, &count)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "maxFrequency", 0, 0, 1e9, &fmax)))
    return rc;
  if (btw_cfg_has(s->node, "list") && (rc = btw_cfg_list_(ctx, s->cfg, s->node, "list", &lst, &nl)))
    return rc;
  size_t *ls = btw_malloc(ctx, (nl ? nl : 1) * sizeof *ls);
  if (!ls) return btw_free(lst), btw_fail(ctx, BTW_ENOMEM, "out of memory");
  for (size_t i = 0; i < nl; i++) {
    /* range first: converting 1e23 to size_t is undefined */
    if (!(lst[i] >= 1 && lst[i] <= 1e9 && lst[i] == floor(lst[i]))) {
      rc = btw_cfg_fail(ctx, s->cfg, s->node,
                        "attribute 'list': entry %zu = %g: expected a mode number, a whole number "
                        "in [1, 1e9]",
                        i + 1, lst[i]);
      btw_free(ls), btw_free(lst);
      return rc;
    }
    ls[i] = (size_t)lst[i];
  }
  btw_mode_selection sel = {.count = (size_t)count, .max_frequency_hz = fmax, .list = ls, .n_list = nl};
  rc = btw_modal_select(ctx, m, &sel);
  if (rc) btw_fail_prefix(ctx, "%s:%d: <modes> ", btw_config_file(s->cfg), btw_cfg_line(s->node));
  btw_free(ls), btw_free(lst);
  return rc;
}

static int apply_damping(btw_ctx *ctx, const src *s, btw_modal *m, int generated) {
  int rc;
  if (!s->node) return generated ? btw_modal_set_damping(ctx, m, 0.005) : 0;
  int has_r = btw_cfg_has(s->node, "ratio"), has_list = btw_cfg_has(s->node, "ratios");
  int has_ray = btw_cfg_has(s->node, "f1") || btw_cfg_has(s->node, "f2") ||
                btw_cfg_has(s->node, "ratio1") || btw_cfg_has(s->node, "ratio2");
  if (has_r + has_ray + has_list != 1)
    return btw_cfg_fail(ctx, s->cfg, s->node,
                        "give either 'ratio' (every mode), 'ratios' (one per mode) or 'f1', "
                        "'ratio1', 'f2', 'ratio2' (Rayleigh)");
  if (has_list) {
    double *z = NULL;
    size_t n = 0;
    if ((rc = btw_cfg_list_(ctx, s->cfg, s->node, "ratios", &z, &n))) return rc;
    rc = btw_modal_set_damping_ratios(ctx, m, z, n);
    btw_free(z);
    if (rc) btw_fail_prefix(ctx, "%s:%d: <damping> ", btw_config_file(s->cfg), btw_cfg_line(s->node));
    return rc;
  }
  if (has_r) {
    double z;
    if ((rc = btw_cfg_double(ctx, s->cfg, s->node, "ratio", 0, 0, 0.999999, &z))) return rc;
    return btw_modal_set_damping(ctx, m, z);
  }
  double f1, f2, z1, z2;
  if ((rc = btw_cfg_double_required(ctx, s->cfg, s->node, "f1", 1e-9, 1e9, &f1)) ||
      (rc = btw_cfg_double_required(ctx, s->cfg, s->node, "ratio1", 0, 0.999999, &z1)) ||
      (rc = btw_cfg_double_required(ctx, s->cfg, s->node, "f2", 1e-9, 1e9, &f2)) ||
      (rc = btw_cfg_double_required(ctx, s->cfg, s->node, "ratio2", 0, 0.999999, &z2)))
    return rc;
  rc = btw_modal_set_rayleigh(ctx, m, f1, z1, f2, z2);
  if (rc) btw_fail_prefix(ctx, "%s:%d: <damping> ", btw_config_file(s->cfg), btw_cfg_line(s->node));
  return rc;
}

static int read_deck(btw_ctx *ctx, const src *s, double default_length, btw_deck *d) {
  memset(d, 0, sizeof *d);
  const char *edge = "bridge";
  int rc;
  if ((rc = btw_cfg_string(ctx, s->cfg, s->node, "edge", "bridge", &edge)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "start", 0, 0, 1e9, &d->start_m)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "length", default_length, 1e-6, 1e9, &d->length_m)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "laneWidth", 3.75, 0.5, 10, &d->lane_width_m)) ||
      (rc = btw_cfg_double(ctx, s->cfg, s->node, "surfaceHeight", 0, -50, 50, &d->surface_height_m)))
    return rc;
  if (strlen(edge) >= sizeof d->edge)
    return btw_cfg_fail(ctx, s->cfg, s->node, "attribute 'edge' = '%s': too long", edge);
  snprintf(d->edge, sizeof d->edge, "%s", edge);
  int seen[BTW_DECK_MAX_LANES] = {0};
  for (const btw_cfg_node *l = s->node ? btw_cfg_child(s->node, "lane") : NULL; l;
       l = btw_cfg_next(l, "lane")) {
    long idx;
    double off;
    if ((rc = btw_cfg_long(ctx, s->cfg, l, "index", 0, 0, BTW_DECK_MAX_LANES - 1, &idx)) ||
        (rc = btw_cfg_double_required(ctx, s->cfg, l, "offset", -100, 100, &off)))
      return rc;
    if (seen[idx]) return btw_cfg_fail(ctx, s->cfg, l, "lane %ld is given twice", idx);
    seen[idx] = 1;
    d->lane_offset_m[idx] = off;
    if ((size_t)idx + 1 > d->n_lanes) d->n_lanes = (size_t)idx + 1;
  }
  for (size_t i = 0; i < d->n_lanes; i++)
    if (!seen[i])
      return btw_cfg_fail(ctx, s->cfg, s->node, "lane %zu is missing: lanes are numbered 0, 1, … "
                                                "from the slow (right) lane",
                          i);
  if (d->n_lanes == 0) {
    /* two lanes either side of the shear centre */
    d->n_lanes = 2;
    d->lane_offset_m[0] = -0.5 * d->lane_width_m;
    d->lane_offset_m[1] = 0.5 * d->lane_width_m;
  }
  return 0;
}

/* Where a bridge's response is usually reported: the middle of its main
 * span (cableStayed@mainSpan, else the longest of the generator's spans),
 * or of the deck when the modes come from a file. */
static int main_span_middle(btw_ctx *ctx, const src *gen, int which, btw_bridge *b) {
  b->main_span_mid_m = 0.5 * b->deck.length_m;
  if (which < 2) return 0;
  double *spans = NULL;
  size_t ns = 0;
  int rc = btw_cfg_list_(ctx, gen->cfg, gen->node, "spans", &spans, &ns);
  if (rc || ns == 0) return btw_free(spans), rc;
  long main_span = 0;
  if (btw_cfg_has(gen->node, "mainSpan") &&
      (rc = btw_cfg_long(ctx, gen->cfg, gen->node, "mainSpan", 1, 1, (long)ns, &main_span)))
    return btw_free(spans), rc;
  size_t k = 0;
  if (main_span > 0)
    k = (size_t)main_span - 1;
  else
    for (size_t i = 1; i < ns; i++)
      if (spans[i] > spans[k]) k = i;
  double x0 = 0;
  for (size_t i = 0; i < k; i++) x0 += spans[i];
  b->main_span_mid_m = x0 + 0.5 * spans[k];
  btw_free(spans);
  return 0;
}

void btw_bridge_destroy(btw_bridge *b) {
  if (!b) return;
  btw_free(b->name);
  btw_free(b->description_file);
  btw_modal_destroy(b->modal);
  btw_free(b);
}

static const char *const sources[] = {"modal", "import", "girder", "cableStayed"};

/* The bridge file a <bridge> element refers to: its `file`, or — for a
 * study's section without any source of modes — the default bridge
 * (configs/bridges/jinyu.xml), whose elements the section's replace; a
 * stand-alone bridge file must name its source.  *fcfg stays NULL when the
 * element stands alone.  *path (may be NULL) gets the file's path. */
static int resolve_file(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *node,
                        btw_config **fcfg, const btw_cfg_node **fnode, char **path_out) {
  *fcfg = NULL, *fnode = NULL;
  if (path_out) *path_out = NULL;
  int n_inline = 0;
  for (int i = 0; i < 4; i++) n_inline += btw_cfg_child(node, sources[i]) != NULL;
  int use_default = !n_inline && !btw_cfg_has(node, "file") && node != btw_config_root(cfg);
  if (!btw_cfg_has(node, "file") && !use_default) return 0;
  char *path = NULL;
  int rc = 0;
  if (use_default) {
    path = btw_strdup_printf(ctx, "%s/configs/bridges/jinyu.xml", btw_data_dir());
    if (!path) return ctx->status ? ctx->status : BTW_ENOMEM;
    btw_info(ctx, "bridge: the study names no bridge: using the default %s", path);
  } else if ((rc = btw_cfg_file(ctx, cfg, node, "file", &path))) {
    return rc;
  }
  if (!(rc = btw_config_load(ctx, path, NULL, 0, NULL, fcfg))) {
    *fnode = btw_config_root(*fcfg);
    if (!strcmp(btw_cfg_name(*fnode), "btwsim")) *fnode = btw_cfg_child(*fnode, "bridge");
    if (!*fnode || strcmp(btw_cfg_name(*fnode), "bridge"))
      rc = btw_fail(ctx, BTW_EINVAL, "%s: no <bridge> element", path);
    else if (btw_cfg_has(*fnode, "file"))
      rc = btw_cfg_fail(ctx, *fcfg, *fnode, "a referenced bridge file cannot reference another (file=)");
  }
  if (rc) {
    btw_config_destroy(*fcfg);
    *fcfg = NULL, *fnode = NULL;
  }
  if (path_out) *path_out = path;
  else btw_free(path);
  return rc;
}

int btw_bridge_from_config(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *node,
                           btw_bridge **out) {
  *out = NULL;
  btw_config *fcfg = NULL;
  const btw_cfg_node *fnode = NULL;
  btw_bridge *b = btw_calloc(ctx, 1, sizeof *b);
  if (!b) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  int rc = resolve_file(ctx, cfg, node, &fcfg, &fnode, &b->description_file);
  if (rc) goto done;
  if (!b->description_file && !(b->description_file = btw_strdup(ctx, btw_config_file(cfg)))) {
    rc = BTW_ENOMEM;
    goto done;
  }
  int n_inline = 0;
  for (int i = 0; i < 4; i++) n_inline += btw_cfg_child(node, sources[i]) != NULL;
  const char *name = NULL;
  btw_cfg_string(ctx, cfg, node, "name", NULL, &name);
  if (!name && fnode) btw_cfg_string(ctx, fcfg, fnode, "name", NULL, &name);
  if (!(b->name = btw_strdup(ctx, name ? name : "bridge"))) {
    rc = BTW_ENOMEM;
    goto done;
  }
  src s[4];
  int which = -1, count = 0;
  char names[128] = "";
  for (int i = 0; i < 4; i++) {
    s[i].cfg = n_inline ? cfg : fcfg;
    s[i].node = n_inline ? btw_cfg_child(node, sources[i]) : fnode ? btw_cfg_child(fnode, sources[i]) : NULL;
    if (s[i].node) {
      which = i, count++;
      size_t l = strlen(names);
      snprintf(names + l, sizeof names - l, "%s<%s>", l ? " and " : "", sources[i]);
    }
  }
  if (count != 1) {
    rc = count ? btw_cfg_fail(ctx, cfg, node,
                              "has more than one source of modes (%s): give exactly one", names)
               : btw_cfg_fail(ctx, cfg, node,
                              "needs a source of modes: <modal>, <import>, <girder> or <cableStayed>");
    goto done;
  }
  double length = 0;
  if (which == 0) {
    char *mf = NULL;
    if ((rc = btw_cfg_file(ctx, s[0].cfg, s[0].node, "file", &mf))) goto done;
    rc = btw_modal_read(ctx, mf, &b->modal);
    btw_free(mf);
  } else if (which == 1) {
    rc = build_import(ctx, &s[1], &b->modal);
  } else {
    src fo = pick(cfg, node, fcfg, fnode, "fe");
    rc = build_fe(ctx, &s[which], which == 3, &fo, &b->modal, &length);
  }
  if (rc) goto done;
  const double *x = btw_modal_x(b->modal);
  size_t nn = btw_modal_n_nodes(b->modal);
  if (which < 2) length = x[nn - 1];
  src sd = pick(cfg, node, fcfg, fnode, "deck");
  if ((rc = read_deck(ctx, &sd, length, &b->deck))) goto done;
  if ((rc = main_span_middle(ctx, &s[which], which, b))) goto done;
  double tol = 1e-6 * b->deck.length_m;
  if (x[0] < -tol || x[nn - 1] > b->deck.length_m + tol) {
    rc = btw_fail(ctx, BTW_EINVAL,
                  "%s: the mode shapes span x = %g to %g m, outside the deck [0, %g] m",
                  b->name, x[0], x[nn - 1], b->deck.length_m);
    goto done;
  }
  if (x[0] > 0.01 * b->deck.length_m || x[nn - 1] < 0.99 * b->deck.length_m)
    btw_warn(ctx,
             "%s: the mode shapes cover x = %g to %g m of a %g m deck: wheels outside see no "
             "bridge (for imported modes, check xOrigin)",
             b->name, x[0], x[nn - 1], b->deck.length_m);
  src sm = pick(cfg, node, fcfg, fnode, "modes"), sg = pick(cfg, node, fcfg, fnode, "damping");
  if ((rc = apply_selection(ctx, &sm, b->modal)) || (rc = apply_damping(ctx, &sg, b->modal, which >= 2)))
    goto done;
  if (sd.node && btw_cfg_has(sd.node, "net")) {
    char *net = NULL;
    if ((rc = btw_cfg_file(ctx, sd.cfg, sd.node, "net", &net))) goto done;
    rc = btw_deck_check_net(ctx, &b->deck, net);
    btw_free(net);
    if (rc) goto done;
  }
done:
  btw_config_destroy(fcfg);
  if (rc) {
    btw_bridge_destroy(b);
    return rc;
  }
  *out = b;
  return 0;
}

int btw_bridge_load(btw_ctx *ctx, const char *path, const char *const *overrides,
                    size_t n_overrides, btw_bridge **out) {
  *out = NULL;
  btw_config *cfg = NULL;
  int rc = btw_config_load(ctx, path, overrides, n_overrides, NULL, &cfg);
  if (rc) return rc;
  const btw_cfg_node *root = btw_config_root(cfg);
  if (!strcmp(btw_cfg_name(root), "btwsim")) {
    root = btw_cfg_child(root, "bridge");
    if (!root) { /* a study without a bridge section: the default bridge */
      btw_config_destroy(cfg);
      btw_info(ctx, "bridge: %s has no <bridge> section: using the default bridge", path);
      return btw_bridge_load_default(ctx, out);
    }
  }
  rc = btw_bridge_from_config(ctx, cfg, root, out);
  btw_config_destroy(cfg);
  return rc;
}

int btw_bridge_fe_from_config(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *node,
                              btw_fe **out, int *method, size_t *n_modes) {
  static const char *const mass_ch[] = {"consistent", "lumped", NULL};
  static const char *const beam_ch[] = {"euler-bernoulli", "timoshenko", NULL};
  static const char *const solv_ch[] = {"auto", "dense", "sparse", NULL};
  *out = NULL;
  btw_config *fcfg = NULL;
  const btw_cfg_node *fnode = NULL;
  int rc = resolve_file(ctx, cfg, node, &fcfg, &fnode, NULL);
  if (rc) return rc;
  int n_inline = 0;
  for (int i = 0; i < 4; i++) n_inline += btw_cfg_child(node, sources[i]) != NULL;
  /* the source as btw_bridge_from_config picks it: inline ones first */
  src g = {n_inline ? cfg : fcfg, NULL};
  const btw_cfg_node *where = n_inline ? node : fnode;
  int cs = 0;
  if (where && (g.node = btw_cfg_child(where, "cableStayed"))) cs = 1;
  else if (where) g.node = btw_cfg_child(where, "girder");
  src fo = pick(cfg, node, fcfg, fnode, "fe");
  btw_gen_opts o = {0};
  long nm = 50;
  int meth = 0;
  if (!g.node) {
    rc = btw_cfg_fail(ctx, cfg, node, "has no <girder> or <cableStayed> to build an FE model from");
  } else if (!(rc = btw_cfg_enum(ctx, fo.cfg, fo.node, "mass", mass_ch, 0, &o.mass_kind)) &&
             !(rc = btw_cfg_enum(ctx, fo.cfg, fo.node, "beam", beam_ch, 0, &o.timoshenko)) &&
             !(rc = btw_cfg_enum(ctx, fo.cfg, fo.node, "solver", solv_ch, 0, &meth)) &&
             !(rc = btw_cfg_long(ctx, fo.cfg, fo.node, "modes", 50, 1, 100000, &nm))) {
    double len;
    rc = cs ? btw_gen_cable_stayed_(ctx, g.cfg, g.node, &o, out, &len)
            : btw_gen_girder_(ctx, g.cfg, g.node, &o, out, &len);
  }
  if (method) *method = meth;
  if (n_modes) *n_modes = (size_t)nm;
  btw_config_destroy(fcfg);
  return rc;
}

int btw_bridge_load_fe(btw_ctx *ctx, const char *path, btw_fe **out, int *method,
                       size_t *n_modes) {
  *out = NULL;
  btw_config *cfg = NULL;
  int rc = btw_config_load(ctx, path, NULL, 0, NULL, &cfg);
  if (rc) return rc;
  const btw_cfg_node *node = btw_config_root(cfg);
  if (!strcmp(btw_cfg_name(node), "btwsim")) node = btw_cfg_child(node, "bridge");
  if (!node) rc = btw_fail(ctx, BTW_EINVAL, "%s: the study has no <bridge> section", path);
  else rc = btw_bridge_fe_from_config(ctx, cfg, node, out, method, n_modes);
  btw_config_destroy(cfg);
  return rc;
}

int btw_bridge_load_default(btw_ctx *ctx, btw_bridge **out) {
  *out = NULL;
  char *p = btw_strdup_printf(ctx, "%s/configs/bridges/jinyu.xml", btw_data_dir());
  if (!p) return ctx->status ? ctx->status : BTW_ENOMEM;
  int rc = btw_bridge_load(ctx, p, NULL, 0, out);
  btw_free(p);
  return rc;
}
