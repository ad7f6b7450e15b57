/* generate.c — FE models from a few numbers: a straight girder of one or
 * more spans (<girder>), and a cable-stayed spine model (<cableStayed>).
 *
 * Girder: spine along x at y = z = 0, supports at every span end restrain
 * uy, uz, rx (bearing pairs), the first also ux.
 *
 * Cable-stayed (docs/bridge.md, "The Jinyu model"): the girder is a spine in
 * the shear centre (z = 0) with rigid arms to the cable anchors at
 * y = ±cablePlanes/2; two H-shaped towers at the ends of the main span, legs
 * in the cable planes from z = −below to z = height, a lower cross beam just
 * under the deck (carrying the girder through the springs towerBearing) and
 * an upper one at the top; a fan/semi-harp of `perSide` cables per tower,
 * side and plane.  Each cable is sized so that the girder's dead load
 * tributary to its anchor is carried at the given stress,
 * A = g·m·s/(2σ sin α), which is how stays are dimensioned to first order;
 * that stress gives Ernst's modulus and the geometric stiffness.  The girder
 * itself gets no geometric stiffness (its compression softens the lowest
 * modes by a few per cent at most — Camara et al., J. Bridge Eng. 2014).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_impl.h"

#define G_ACC 9.80665

int btw_cfg_list_(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *node, const char *attr,
                  double **v, size_t *n) {
  *v = NULL, *n = 0;
  const char *s = NULL;
  btw_cfg_string(ctx, cfg, node, attr, NULL, &s);
  if (!s) return btw_cfg_fail(ctx, cfg, node, "attribute '%s' is required", attr);
  size_t cap = 8;
  double *a = btw_malloc(ctx, cap * sizeof *a);
  if (!a) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  const char *p = s;
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == ',') p++;
    if (!*p) break;
    char *end;
    double x = strtod(p, &end);
    if (end == p || !isfinite(x)) {
      btw_free(a);
      return btw_cfg_fail(ctx, cfg, node, "attribute '%s' = '%s': expected a list of numbers", attr, s);
    }
    if (*n == cap) {
      double *b = btw_realloc(ctx, a, 2 * cap * sizeof *b);
      if (!b) return btw_free(a), btw_fail(ctx, BTW_ENOMEM, "out of memory");
      a = b, cap *= 2;
    }
    a[(*n)++] = x;
    p = end;
  }
  *v = a;
  return 0;
}

/* Limits of a generated model (docs/bridge.md): a span at most 100 km, an
 * element at least 1 mm and at least 1/1000 of the section's radius of
 * gyration (shorter ones make K and M singular in double precision: a 0.1 mm
 * span of 20 elements read as a mechanism), at most 200 000 elements. */
#define SPAN_MAX_M 1e5
#define ELEMENT_MIN_M 1e-3
#define ELEMENTS_MAX 200000

/* The shortest element a section allows, m. */
static double element_min(const btw_section *s) {
  double rg = sqrt(fmax(s->Iy, s->Iz) / s->A);
  return fmax(ELEMENT_MIN_M, 1e-3 * rg);
}

static int check_spans(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *node,
                       const double *spans, size_t ns) {
  for (size_t i = 0; i < ns; i++)
    if (!(spans[i] > 0) || spans[i] > SPAN_MAX_M)
      return btw_cfg_fail(ctx, cfg, node, "span %zu = %g m: expected a length > 0 and <= %g m",
                          i + 1, spans[i], SPAN_MAX_M);
  return 0;
}

/* A deck section must carry mass (else no vertical or lateral modes) and
 * should carry a mass moment of inertia (else no torsional modes). */
static int check_deck_mass(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *n,
                           const btw_section *s) {
  if (!(s->mass > 0))
    return btw_cfg_fail(ctx, cfg, n,
                        "attribute 'mass' = %g kg/m: a deck section needs a mass > 0 (structural "
                        "plus non-structural), or the bridge has no vertical or lateral modes",
                        s->mass);
  if (!(s->mass_inertia > 0))
    btw_warn(ctx,
             "%s:%d: <%s> has no massInertia: the deck has no torsional inertia, so the bridge has "
             "no torsional modes (give massInertia, kg·m²/m)",
             btw_config_file(cfg), btw_cfg_line(n), btw_cfg_name(n));
  return 0;
}

static int read_section(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *n, int timo,
                        btw_section *s) {
  int rc = 0;
  const double big = 1e300;
  memset(s, 0, sizeof *s);
  if ((rc = btw_cfg_double_required(ctx, cfg, n, "E", 1e-300, big, &s->E)) ||
      (rc = btw_cfg_double_required(ctx, cfg, n, "G", 1e-300, big, &s->G)) ||
      (rc = btw_cfg_double_required(ctx, cfg, n, "A", 1e-300, big, &s->A)) ||
      (rc = btw_cfg_double_required(ctx, cfg, n, "Iy", 1e-300, big, &s->Iy)) ||
      (rc = btw_cfg_double_required(ctx, cfg, n, "Iz", 1e-300, big, &s->Iz)) ||
      (rc = btw_cfg_double_required(ctx, cfg, n, "J", 1e-300, big, &s->J)) ||
      (rc = btw_cfg_double_required(ctx, cfg, n, "mass", 0, big, &s->mass)) ||
      (rc = btw_cfg_double(ctx, cfg, n, "massInertia", 0, 0, big, &s->mass_inertia)))
    return rc;
  if (timo) {
    /* shear areas default to 5/6 A (solid rectangle); give the webs' area
     * for a box */
    if ((rc = btw_cfg_double(ctx, cfg, n, "Ay", 5.0 / 6 * s->A, 1e-300, big, &s->Ay)) ||
        (rc = btw_cfg_double(ctx, cfg, n, "Az", 5.0 / 6 * s->A, 1e-300, big, &s->Az)))
      return rc;
  }
  return 0;
}

static int fail_fe(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *n) {
  /* put the element's location in front of an FE builder's message */
  return btw_fail_prefix(ctx, "%s:%d: <%s> ", btw_config_file(cfg), btw_cfg_line(n), btw_cfg_name(n));
}

int btw_gen_girder_(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *node,
                    const btw_gen_opts *o, btw_fe **out, double *length) {
  *out = NULL;
  double *spans = NULL;
  size_t ns = 0;
  long per = 0;
  btw_section s;
  int rc;
  if ((rc = btw_cfg_list_(ctx, cfg, node, "spans", &spans, &ns))) return rc;
  if ((rc = check_spans(ctx, cfg, node, spans, ns))) return btw_free(spans), rc;
  if (ns == 0) return btw_free(spans), btw_cfg_fail(ctx, cfg, node, "attribute 'spans': no span given");
  if ((rc = btw_cfg_long(ctx, cfg, node, "elementsPerSpan", 20, 2, 100000, &per)) ||
      (rc = read_section(ctx, cfg, node, o->timoshenko, &s)) ||
      (rc = check_deck_mass(ctx, cfg, node, &s))) {
    btw_free(spans);
    return rc;
  }
  if ((double)ns * (double)per > ELEMENTS_MAX) {
    btw_free(spans);
    return btw_cfg_fail(ctx, cfg, node, "%zu spans of %ld elements: at most %d elements in all",
                        ns, per, ELEMENTS_MAX);
  }
  for (size_t i = 0; i < ns; i++)
    if (spans[i] / (double)per < element_min(&s)) {
      double v = spans[i];
      btw_free(spans);
      return btw_cfg_fail(ctx, cfg, node,
                          "span %zu = %g m of %ld elements: elements of %g m are shorter than "
                          "%g m (1 mm, and 1/1000 of the section's radius of gyration): the FE "
                          "model cannot resolve them; use longer spans or fewer elements",
                          i + 1, v, per, v / (double)per, element_min(&s));
    }
  btw_fe *fe = NULL;
  if ((rc = btw_fe_create(ctx, o->mass_kind, &fe))) return btw_free(spans), rc;
  size_t nn = ns * (size_t)per + 1;
  long *deck = btw_malloc(ctx, nn * sizeof *deck);
  if (!deck) {
    btw_free(spans), btw_fe_destroy(fe);
    return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  }
  double x0 = 0;
  size_t q = 0;
  deck[q++] = btw_fe_node(ctx, fe, 0, 0, 0);
  rc = deck[0] < 0 ? (int)deck[0] : btw_fe_fix(ctx, fe, deck[0], BTW_UX | BTW_UY | BTW_UZ | BTW_RX);
  for (size_t i = 0; i < ns && !rc; i++) {
    for (long e = 1; e <= per && !rc; e++) {
      long nd = btw_fe_node(ctx, fe, x0 + spans[i] * (double)e / (double)per, 0, 0);
      if (nd < 0) rc = (int)nd;
      else if (btw_fe_beam(ctx, fe, deck[q - 1], nd, &s, NULL) < 0) rc = ctx->status;
      deck[q++] = nd;
    }
    x0 += spans[i];
    if (!rc) rc = btw_fe_fix(ctx, fe, deck[q - 1], BTW_UY | BTW_UZ | BTW_RX);
  }
  double r = s.mass > 0 && s.mass_inertia > 0 ? sqrt(s.mass_inertia / s.mass) : 1.0;
  if (!rc) rc = btw_fe_set_deck(ctx, fe, deck, q, 0, r);
  btw_free(deck), btw_free(spans);
  if (rc) {
    btw_fe_destroy(fe);
    return fail_fe(ctx, cfg, node), rc;
  }
  *length = x0;
  *out = fe;
  return 0;
}

/* ---- cable-stayed spine model --------------------------------------------- */
typedef struct cs_section {
  double from, to;
  btw_section s;
} cs_section;

static const btw_section *section_at(const cs_section *secs, size_t n, double x) {
  for (size_t i = 0; i < n; i++)
    if (x >= secs[i].from && x <= secs[i].to) return &secs[i].s;
  return NULL;
}

static long nearest(const double *xs, size_t n, double x) {
  size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (xs[mid] <= x) lo = mid;
    else hi = mid;
  }
  return fabs(xs[lo] - x) <= fabs(xs[hi] - x) ? (long)lo : (long)hi;
}

typedef struct cs_model {
  btw_ctx *ctx;
  btw_fe *fe;
  double *xs;  /* deck node x */
  long *deck;  /* deck node ids */
  size_t nd;
  long *anchor[2]; /* per deck node and plane: anchor node id or -1 */
} cs_model;

/* A tower leg from z0 to the top, with nodes at every height in zs (sorted);
 * elements no longer than hmax between them.  Returns the node ids at zs. */
static int leg(cs_model *m, double x, double y, const double *zs, size_t nz, double hmax,
               const btw_section *s, long *ids) {
  long prev = -1;
  for (size_t i = 0; i < nz; i++) {
    if (i > 0) {
      int ne = (int)ceil((zs[i] - zs[i - 1]) / hmax - 1e-9);
      for (int e = 1; e < ne; e++) {
        long n = btw_fe_node(m->ctx, m->fe, x, y, zs[i - 1] + (zs[i] - zs[i - 1]) * e / ne);
        if (n < 0 || btw_fe_beam(m->ctx, m->fe, prev, n, s, NULL) < 0) return m->ctx->status;
        prev = n;
      }
    }
    long n = btw_fe_node(m->ctx, m->fe, x, y, zs[i]);
    if (n < 0) return (int)n;
    if (prev >= 0 && btw_fe_beam(m->ctx, m->fe, prev, n, s, NULL) < 0) return m->ctx->status;
    ids[i] = prev = n;
  }
  return 0;
}

/* A cross beam between two leg nodes at the same height, `ne` elements;
 * returns the middle node. */
static long cross_beam(cs_model *m, long a, long b, int ne, const btw_section *s) {
  const double up[3] = {0, 0, 1};
  /* copies: adding nodes may move fe->xyz */
  double xa[3], xb[3];
  memcpy(xa, m->fe->xyz + 3 * a, sizeof xa);
  memcpy(xb, m->fe->xyz + 3 * b, sizeof xb);
  long prev = a, mid = -1;
  for (int e = 1; e <= ne; e++) {
    long n = e == ne ? b
                     : btw_fe_node(m->ctx, m->fe, xa[0] + (xb[0] - xa[0]) * e / ne,
                                   xa[1] + (xb[1] - xa[1]) * e / ne, xa[2] + (xb[2] - xa[2]) * e / ne);
    if (n < 0 || btw_fe_beam(m->ctx, m->fe, prev, n, s, up) < 0) return -1;
    if (2 * e == ne) mid = n;
    prev = n;
  }
  return mid;
}

int btw_gen_cable_stayed_(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *node,
                          const btw_gen_opts *o, btw_fe **out, double *length) {
  *out = NULL;
  int rc = 0;
  double *spans = NULL, *bear = NULL;
  size_t ns = 0, nbear = 0;
  long main_span = 0, per_side = 0;
  double planes = 0, h = 0;
  cs_section *secs = NULL;
  size_t nsec = 0;
  btw_section tower, xbeam;
  double t_height = 0, t_below = 0;
  double c_spacing, c_tspacing, c_first, c_E, c_sigma, c_rho, c_factor;
  cs_model m = {.ctx = ctx};
  const btw_cfg_node *nt = btw_cfg_child(node, "tower"), *nx = btw_cfg_child(node, "crossBeam"),
                     *nc = btw_cfg_child(node, "cables");
  if ((rc = btw_cfg_list_(ctx, cfg, node, "spans", &spans, &ns))) goto done;
  if (ns < 3) {
    rc = btw_cfg_fail(ctx, cfg, node,
                      "attribute 'spans': %zu spans: expected at least 3 (a main span and a side "
                      "span on each side)",
                      ns);
    goto done;
  }
  if ((rc = btw_cfg_long(ctx, cfg, node, "mainSpan", 0, 1, (long)ns, &main_span))) goto done;
  if (main_span < 2 || main_span >= (long)ns) {
    rc = btw_cfg_fail(ctx, cfg, node,
                      "attribute 'mainSpan' = %ld: expected a span with side spans on both sides "
                      "(2 to %zu)",
                      main_span, ns - 1);
    goto done;
  }
  if ((rc = check_spans(ctx, cfg, node, spans, ns))) goto done;
  if ((rc = btw_cfg_double_required(ctx, cfg, node, "cablePlanes", 1e-3, 1e3, &planes)) ||
      (rc = btw_cfg_double(ctx, cfg, node, "elementLength", 4.0, 0.1, 100, &h)))
    goto done;
  if (btw_cfg_has(node, "towerBearing")) {
    if ((rc = btw_cfg_list_(ctx, cfg, node, "towerBearing", &bear, &nbear))) goto done;
    if (nbear != 6) {
      rc = btw_cfg_fail(ctx, cfg, node,
                        "attribute 'towerBearing': %zu values: expected 6 (kx ky kz krx kry krz, N/m "
                        "and N·m/rad)",
                        nbear);
      goto done;
    }
  }
  for (const btw_cfg_node *s = btw_cfg_child(node, "section"); s; s = btw_cfg_next(s, "section")) {
    cs_section *g = btw_realloc(ctx, secs, (nsec + 1) * sizeof *g);
    if (!g) {
      rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
      goto done;
    }
    secs = g;
    if ((rc = btw_cfg_double_required(ctx, cfg, s, "from", -1e9, 1e9, &secs[nsec].from)) ||
        (rc = btw_cfg_double_required(ctx, cfg, s, "to", -1e9, 1e9, &secs[nsec].to)) ||
        (rc = read_section(ctx, cfg, s, o->timoshenko, &secs[nsec].s)) ||
        (rc = check_deck_mass(ctx, cfg, s, &secs[nsec].s)))
      goto done;
    nsec++;
  }
  if ((rc = read_section(ctx, cfg, nt, o->timoshenko, &tower)) ||
      (rc = btw_cfg_double_required(ctx, cfg, nt, "height", 1, 1e3, &t_height)) ||
      (rc = btw_cfg_double_required(ctx, cfg, nt, "below", 3.5, 1e3, &t_below)) ||
      (rc = read_section(ctx, cfg, nx, o->timoshenko, &xbeam)) ||
      (rc = btw_cfg_long(ctx, cfg, nc, "perSide", 0, 1, 1000, &per_side)) ||
      (rc = btw_cfg_double_required(ctx, cfg, nc, "spacing", 0.5, 1e3, &c_spacing)) ||
      (rc = btw_cfg_double_required(ctx, cfg, nc, "towerSpacing", 0.1, 1e2, &c_tspacing)) ||
      (rc = btw_cfg_double(ctx, cfg, nc, "firstOffset", c_spacing, 0.5, 1e3, &c_first)) ||
      (rc = btw_cfg_double_required(ctx, cfg, nc, "E", 1e6, 1e13, &c_E)) ||
      (rc = btw_cfg_double_required(ctx, cfg, nc, "stress", 1e3, 1e10, &c_sigma)) ||
      (rc = btw_cfg_double_required(ctx, cfg, nc, "density", 1, 1e5, &c_rho)) ||
      (rc = btw_cfg_double(ctx, cfg, nc, "massFactor", 1.0, 1.0, 10, &c_factor)))
    goto done;
  double xb[64];
  if (ns > 63) {
    rc = btw_cfg_fail(ctx, cfg, node, "%zu spans: at most 63", ns);
    goto done;
  }
  xb[0] = 0;
  for (size_t i = 0; i < ns; i++) xb[i + 1] = xb[i] + spans[i];
  double xt[2] = {xb[main_span - 1], xb[main_span]}, total = xb[ns];
  double l_main = spans[main_span - 1];
  double z_top_anchor = t_height - 2.0, z_low_anchor = z_top_anchor - (double)(per_side - 1) * c_tspacing;
  if (z_low_anchor < 10) {
    rc = btw_cfg_fail(ctx, cfg, nc,
                      "%ld cables at %g m on a tower %g m high: the lowest anchor is at %g m, "
                      "expected >= 10 m above the deck",
                      per_side, c_tspacing, t_height, z_low_anchor);
    goto done;
  }
  if (c_first + (double)(per_side - 1) * c_spacing > l_main / 2 - c_spacing / 4) {
    rc = btw_cfg_fail(ctx, cfg, nc,
                      "%ld cables at %g m from %g m reach %g m into the main span: expected at "
                      "most half of it (%g m)",
                      per_side, c_spacing, c_first, c_first + (double)(per_side - 1) * c_spacing,
                      l_main / 2);
    goto done;
  }
  {
    double ne = 0;
    for (size_t i = 0; i < ns; i++) ne += ceil(spans[i] / h); /* spans <= 1e5, h >= 0.1 */
    if (ne > ELEMENTS_MAX) {
      rc = btw_cfg_fail(ctx, cfg, node,
                        "%g m of girder in elements of %g m: %.0f elements, at most %d", total, h,
                        ne, ELEMENTS_MAX);
      goto done;
    }
  }
  if ((rc = btw_fe_create(ctx, o->mass_kind, &m.fe))) goto done;
  /* deck spine */
  size_t cap = 1;
  for (size_t i = 0; i < ns; i++) cap += (size_t)ceil(spans[i] / h);
  m.xs = btw_malloc(ctx, cap * sizeof *m.xs);
  m.deck = btw_malloc(ctx, cap * sizeof *m.deck);
  m.anchor[0] = btw_malloc(ctx, cap * sizeof(long));
  m.anchor[1] = btw_malloc(ctx, cap * sizeof(long));
  if (!m.xs || !m.deck || !m.anchor[0] || !m.anchor[1]) {
    rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
    goto done;
  }
  m.xs[0] = 0;
  m.deck[0] = btw_fe_node(ctx, m.fe, 0, 0, 0);
  m.nd = 1;
  for (size_t i = 0; i < ns; i++) {
    size_t ne = (size_t)ceil(spans[i] / h);
    for (size_t e = 1; e <= ne; e++) {
      double x = e == ne ? xb[i + 1] : xb[i] + spans[i] * (double)e / (double)ne;
      const btw_section *s = section_at(secs, nsec, 0.5 * (x + m.xs[m.nd - 1]));
      if (!s) {
        rc = btw_cfg_fail(ctx, cfg, node, "no <section> covers the girder at x = %g m",
                          0.5 * (x + m.xs[m.nd - 1]));
        goto done;
      }
      long n = btw_fe_node(ctx, m.fe, x, 0, 0);
      if (n < 0 || btw_fe_beam(ctx, m.fe, m.deck[m.nd - 1], n, s, NULL) < 0) {
        rc = ctx->status;
        goto done;
      }
      m.xs[m.nd] = x, m.deck[m.nd++] = n;
    }
  }
  for (size_t j = 0; j < m.nd; j++) m.anchor[0][j] = m.anchor[1][j] = -1;
  /* piers and abutments (not the towers): bearing pairs */
  for (size_t i = 0; i <= ns; i++) {
    if ((long)i == main_span - 1 || (long)i == main_span) continue;
    long j = nearest(m.xs, m.nd, xb[i]);
    if ((rc = btw_fe_fix(ctx, m.fe, m.deck[j], BTW_UY | BTW_UZ | BTW_RX))) goto done;
  }
  /* towers */
  size_t nz = 3 + (size_t)per_side;
  double *zs = btw_malloc(ctx, nz * sizeof *zs);
  long *ids = btw_malloc(ctx, 2 * nz * sizeof *ids);
  if (!zs || !ids) {
    btw_free(zs), btw_free(ids);
    rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
    goto done;
  }
  const double z_cb = -3.0; /* lower cross beam under the girder */
  zs[0] = -t_below, zs[1] = z_cb;
  for (long i = 0; i < per_side; i++) zs[2 + i] = z_low_anchor + (double)i * c_tspacing;
  zs[nz - 1] = t_height;
  const double kb_def[6] = {0, 1e10, 1e10, 1e11, 0, 0};
  const double *kb = bear ? bear : kb_def;
  const btw_section *sec_girder_main = section_at(secs, nsec, 0.5 * (xt[0] + xt[1]));
  for (int t = 0; t < 2 && !rc; t++) {
    for (int p = 0; p < 2 && !rc; p++) {
      if ((rc = leg(&m, xt[t], (p ? 0.5 : -0.5) * planes, zs, nz, 6.0, &tower, ids + p * nz))) break;
      if ((rc = btw_fe_fix(ctx, m.fe, ids[p * nz], BTW_ALL_DOF))) break;
    }
    if (rc) break;
    long mid = cross_beam(&m, ids[1], ids[nz + 1], 6, &xbeam);
    if (mid < 0 || cross_beam(&m, ids[nz - 1], ids[2 * nz - 1], 6, &xbeam) < 0) {
      rc = ctx->status;
      break;
    }
    long jt = nearest(m.xs, m.nd, xt[t]);
    if ((rc = btw_fe_spring(ctx, m.fe, m.deck[jt], mid, kb))) break;
    /* cables: side 0 towards the main span, side 1 towards the back span */
    for (int side = 0; side < 2 && !rc; side++) {
      double dir = (t == 0) == (side == 0) ? 1 : -1;
      double avail = dir > 0 ? total - xt[t] : xt[t];
      double sp = c_spacing;
      if (side == 1) {
        double fit = (avail - 5.0 - c_first) / (double)(per_side > 1 ? per_side - 1 : 1);
        if (fit < sp) sp = fit;
        if (sp < h) {
          rc = btw_cfg_fail(ctx, cfg, nc, "the back span of tower %d is too short for %ld cables",
                            t + 1, per_side);
          break;
        }
      }
      for (long i = 0; i < per_side && !rc; i++) {
        double xa = xt[t] + dir * (c_first + (double)i * sp);
        long j = nearest(m.xs, m.nd, xa);
        const btw_section *gs = section_at(secs, nsec, m.xs[j]);
        if (!gs) gs = sec_girder_main;
        for (int p = 0; p < 2 && !rc; p++) {
          double y = (p ? 0.5 : -0.5) * planes;
          if (m.anchor[p][j] >= 0) {
            rc = btw_cfg_fail(ctx, cfg, nc,
                              "two cables meet at the deck at x = %g m: reduce elementLength or "
                              "change the spacing",
                              m.xs[j]);
            break;
          }
          long a = btw_fe_node(ctx, m.fe, m.xs[j], y, 0);
          if (a < 0 || (rc = btw_fe_rigid(ctx, m.fe, m.deck[j], a))) {
            rc = ctx->status;
            break;
          }
          m.anchor[p][j] = a;
          long top = ids[p * nz + 2 + (size_t)i];
          double dx = xt[t] - m.xs[j], dz = zs[2 + i];
          double lc = sqrt(dx * dx + dz * dz), sin_a = dz / lc;
          /* dead load of the girder tributary to this anchor, one plane */
          double area = G_ACC * gs->mass * sp / 2 / (c_sigma * sin_a);
          if (btw_fe_cable(ctx, m.fe, a, top, c_E, area, c_rho * area * c_factor, c_sigma,
                           c_rho * c_factor * G_ACC) < 0)
            rc = ctx->status;
        }
      }
    }
  }
  btw_free(zs), btw_free(ids);
  if (rc) goto done;
  {
    double r = 0.5 * planes;
    if ((rc = btw_fe_set_deck(ctx, m.fe, m.deck, m.nd, 0, r))) goto done;
  }
  *length = total;
  *out = m.fe;
  m.fe = NULL;
done:
  if (rc && m.fe && !ctx->message[0]) btw_fail(ctx, rc, "building the cable-stayed model failed");
  btw_fe_destroy(m.fe);
  btw_free(m.xs), btw_free(m.deck), btw_free(m.anchor[0]), btw_free(m.anchor[1]);
  btw_free(spans), btw_free(bear), btw_free(secs);
  return rc;
}
