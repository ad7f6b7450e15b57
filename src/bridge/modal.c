/* modal.c — the modal bridge object: validation, accessors, mode selection,
 * damping, and evaluation of the modal rows at a wheel.
 *
 * Invariants: x strictly increasing (n >= 2); every table value, frequency
 * and damping finite; f > 0; 0 <= ζ < 1; W, V, T always present.  The object
 * never changes size after creation except by btw_modal_select, which only
 * shrinks the mode count in place.
 *
 * Interpolation (docs/bridge.md): cubic Hermite on each node interval.  A
 * component with nodal slopes uses them; one without uses at node j the
 * slope of the cubic through 4 neighbouring nodes (Lagrange), so a cubic is
 * reproduced exactly and the interpolant is C¹.  Evaluation combines the
 * nodal rows with at most 8 weights per component, so its cost is O(modes)
 * and independent of the number of nodes; the interval comes from a uniform
 * grid (no search from the deck start).
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_impl.h"

static const char *const type_names[] = {"vertical", "lateral", "torsional", "longitudinal",
                                         "other"};

const char *btw_mode_type_name(int type) {
  return type >= 0 && type <= BTW_MODE_OTHER ? type_names[type] : "unknown";
}

int btw_comp_index_(unsigned flag) {
  for (int i = 0; i < 6; i++)
    if (flag == (1u << i)) return i;
  return -1;
}

void btw_modal_destroy(btw_modal *m) {
  if (!m) return;
  btw_free(m->x);
  btw_free(m->table);
  btw_free(m->freq_hz);
  btw_free(m->omega);
  btw_free(m->zeta);
  btw_free(m->type);
  btw_free(m->st);
  btw_free(m->sw);
  btw_free(m->gi);
  btw_free(m->slopes);
  btw_free(m);
}

/* Slope weights at node j from the cubic (or lower, for n < 4) through
 * nodes st..st+q-1: derivative of the Lagrange basis at x_j. */
static void stencil(btw_modal *m, size_t j) {
  size_t n = m->n, q = n < 4 ? n : 4;
  long s = (long)j - 1;
  if (s < 0) s = 0;
  if ((size_t)s + q > n) s = (long)(n - q);
  m->st[j] = s;
  const double *x = m->x + s;
  double xj = m->x[j];
  for (size_t a = 0; a < 4; a++) {
    double w = 0;
    if (a < q) {
      /* L_a'(xj) = sum_{b != a} 1/(x_a - x_b) prod_{c != a,b} (xj - x_c)/(x_a - x_c) */
      for (size_t b = 0; b < q; b++) {
        if (b == a) continue;
        double t = 1.0 / (x[a] - x[b]);
        for (size_t c = 0; c < q; c++)
          if (c != a && c != b) t *= (xj - x[c]) / (x[a] - x[c]);
        w += t;
      }
    }
    m->sw[4 * j + a] = w;
  }
}

/* The stencil slopes of the components without slope data (see slopes). */
static void fill_slopes(btw_modal *m) {
  const size_t M = m->m, nc = m->nc;
  for (int c = 0; c < 3; c++) {
    if (m->col[c + 3] >= 0) continue;
    for (size_t j = 0; j < m->n; j++) {
      double *out = m->slopes + (j * 3 + (size_t)c) * M;
      memset(out, 0, M * sizeof *out);
      for (int q = 0; q < 4; q++) {
        double w = m->sw[4 * j + q];
        if (w == 0) continue;
        const double *v = m->table + ((size_t)(m->st[j] + q) * nc + (size_t)m->col[c]) * M;
        for (size_t k = 0; k < M; k++) out[k] += w * v[k];
      }
    }
  }
}

static int build_index(btw_ctx *ctx, btw_modal *m) {
  size_t n = m->n;
  m->st = btw_calloc(ctx, n, sizeof *m->st);
  m->sw = btw_calloc(ctx, 4 * n, sizeof *m->sw);
  m->slopes = btw_calloc(ctx, 3 * n * m->m, sizeof *m->slopes);
  /* Cells no wider than the mean spacing, so a cell holds few nodes; at most
   * 4n cells so the index stays small next to the shape table. */
  double span = m->x[n - 1] - m->x[0];
  double hmin = span;
  for (size_t j = 0; j + 1 < n; j++) hmin = fmin(hmin, m->x[j + 1] - m->x[j]);
  /* in double first: span / hmin can exceed any size_t (x = 0, 1e-300, 1e300) */
  double want = ceil(span / hmin);
  size_t nc = want < (double)(4 * n) ? (size_t)want : 4 * n;
  if (nc < n - 1) nc = n - 1;
  m->ncell = nc;
  m->cell = span / (double)nc;
  m->inv_cell = 1.0 / m->cell;
  m->gi = btw_calloc(ctx, nc + 1, sizeof *m->gi);
  if (!m->st || !m->sw || !m->gi || !m->slopes) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  for (size_t j = 0; j < n; j++) stencil(m, j);
  fill_slopes(m);
  size_t i = 0;
  for (size_t c = 0; c <= nc; c++) {
    double xc = m->x[0] + (double)c * m->cell;
    while (i + 2 < n && m->x[i + 1] <= xc) i++;
    m->gi[c] = (long)i;
  }
  return 0;
}

static int check_spec(btw_ctx *ctx, const btw_modal_spec *s) {
  if ((s->comps & BTW_COMP_WVT) != BTW_COMP_WVT)
    return btw_fail(ctx, BTW_EINVAL, "mode shapes need the components w, v and theta");
  if (s->comps & ~63u) return btw_fail(ctx, BTW_EINVAL, "unknown mode-shape component");
  if (s->n_nodes < 2)
    return btw_fail(ctx, BTW_EINVAL, "%zu deck nodes: expected at least 2", s->n_nodes);
  if (s->n_modes < 1) return btw_fail(ctx, BTW_EINVAL, "no modes: expected at least 1");
  for (size_t j = 0; j < s->n_nodes; j++) {
    if (!isfinite(s->x[j]))
      return btw_fail(ctx, BTW_EINVAL, "node %zu: x = %g is not a finite number", j + 1, s->x[j]);
    /* beyond the bounds (no deck, no mass-normalised shape comes near)
     * interpolation products overflow to inf (found by fuzz_import) */
    if (fabs(s->x[j]) > BTW_MODAL_X_MAX)
      return btw_fail(ctx, BTW_EINVAL, "node %zu: x = %g m: expected |x| <= %g m", j + 1, s->x[j],
                      BTW_MODAL_X_MAX);
    if (j > 0 && !(s->x[j] > s->x[j - 1]))
      return btw_fail(ctx, BTW_EINVAL,
                      "node %zu: x = %.9g m is not greater than the previous node's x = %.9g m: "
                      "x must increase strictly",
                      j + 1, s->x[j], s->x[j - 1]);
  }
  for (size_t k = 0; k < s->n_modes; k++) {
    double f = s->freq_hz[k];
    if (!isfinite(f) || f <= 0)
      return btw_fail(ctx, BTW_EINVAL, "mode %zu: frequency %g Hz: expected a finite number > 0",
                      k + 1, f);
    double z = s->damping ? s->damping[k] : 0;
    if (!(z >= 0 && z < 1))
      return btw_fail(ctx, BTW_EINVAL, "mode %zu: damping ratio %g: expected a number in [0, 1)",
                      k + 1, z);
    if (s->type && (s->type[k] < 0 || s->type[k] > BTW_MODE_OTHER))
      return btw_fail(ctx, BTW_EINVAL, "mode %zu: unknown mode type %d", k + 1, s->type[k]);
  }
  size_t nc = 0;
  for (int c = 0; c < 6; c++) nc += (s->comps >> c) & 1u;
  size_t total = s->n_nodes * nc * s->n_modes;
  for (size_t i = 0; i < total; i++)
    if (!(fabs(s->table[i]) <= BTW_MODAL_VALUE_MAX)) {
      size_t j = i / (nc * s->n_modes), k = i % s->n_modes;
      if (!isfinite(s->table[i]))
        return btw_fail(ctx, BTW_EINVAL, "node %zu, mode %zu: mode-shape value is not finite",
                        j + 1, k + 1);
      return btw_fail(ctx, BTW_EINVAL,
                      "node %zu, mode %zu: mode-shape value %g: expected a magnitude <= %g (SI, "
                      "mass-normalised)",
                      j + 1, k + 1, s->table[i], BTW_MODAL_VALUE_MAX);
    }
  return 0;
}

/* Mode type by the dominant deck component: sums of w², v², (rθ)². */
static int classify(const btw_modal *m, size_t k, double r) {
  double e[3] = {0, 0, 0};
  for (size_t j = 0; j < m->n; j++)
    for (int c = 0; c < 3; c++) {
      double v = m->table[(j * m->nc + (size_t)m->col[c]) * m->m + k];
      e[c] += c == 2 ? r * r * v * v : v * v;
    }
  int best = 0;
  for (int c = 1; c < 3; c++)
    if (e[c] > e[best]) best = c;
  return best; /* BTW_MODE_VERTICAL, LATERAL, TORSIONAL in that order */
}

int btw_modal_create(btw_ctx *ctx, const btw_modal_spec *s, const char *what, btw_modal **out) {
  *out = NULL;
  int rc = check_spec(ctx, s);
  if (rc) {
    if (what) btw_fail_prefix(ctx, "%s: ", what);
    return rc;
  }
  btw_modal *m = btw_calloc(ctx, 1, sizeof *m);
  if (!m) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  m->n = s->n_nodes;
  m->m = s->n_modes;
  m->comps = s->comps;
  for (int c = 0; c < 6; c++) m->col[c] = (s->comps >> c) & 1u ? (int)m->nc++ : -1;
  m->x = btw_malloc(ctx, m->n * sizeof *m->x);
  m->table = btw_malloc(ctx, m->n * m->nc * m->m * sizeof *m->table);
  m->freq_hz = btw_malloc(ctx, m->m * sizeof(double));
  m->omega = btw_malloc(ctx, m->m * sizeof(double));
  m->zeta = btw_calloc(ctx, m->m, sizeof(double));
  m->type = btw_malloc(ctx, m->m * sizeof(int));
  if (!m->x || !m->table || !m->freq_hz || !m->omega || !m->zeta || !m->type) {
    btw_modal_destroy(m);
    return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  }
  memcpy(m->x, s->x, m->n * sizeof *m->x);
  memcpy(m->table, s->table, m->n * m->nc * m->m * sizeof *m->table);
  double r = s->radius_m > 0 ? s->radius_m : 1.0;
  for (size_t k = 0; k < m->m; k++) {
    m->freq_hz[k] = s->freq_hz[k];
    m->omega[k] = 2 * M_PI * s->freq_hz[k];
    if (s->damping) m->zeta[k] = s->damping[k];
    m->type[k] = s->type ? s->type[k] : classify(m, k, r);
  }
  if ((rc = build_index(ctx, m))) {
    btw_modal_destroy(m);
    return rc;
  }
  *out = m;
  return 0;
}

btw_modal *btw_modal_clone(btw_ctx *ctx, const btw_modal *m) {
  btw_modal_spec s = {.n_nodes = m->n, .n_modes = m->m, .comps = m->comps, .x = m->x,
                      .table = m->table, .freq_hz = m->freq_hz, .damping = m->zeta,
                      .type = m->type};
  btw_modal *c = NULL;
  btw_modal_create(ctx, &s, NULL, &c);
  return c;
}

size_t btw_modal_n_modes(const btw_modal *m) { return m->m; }
size_t btw_modal_n_nodes(const btw_modal *m) { return m->n; }
unsigned btw_modal_comps(const btw_modal *m) { return m->comps; }
const double *btw_modal_x(const btw_modal *m) { return m->x; }
const double *btw_modal_omega(const btw_modal *m) { return m->omega; }
const double *btw_modal_damping(const btw_modal *m) { return m->zeta; }
double btw_modal_frequency_hz(const btw_modal *m, size_t k) { return m->freq_hz[k]; }
int btw_modal_type(const btw_modal *m, size_t k) { return m->type[k]; }

double btw_modal_value(const btw_modal *m, size_t j, unsigned comp, size_t k) {
  int c = btw_comp_index_(comp);
  if (c < 0 || m->col[c] < 0 || j >= m->n || k >= m->m) return 0;
  return m->table[(j * m->nc + (size_t)m->col[c]) * m->m + k];
}

size_t btw_modal_table_bytes(const btw_modal *m) { return m->n * m->nc * m->m * sizeof(double); }

size_t btw_modal_bytes(const btw_modal *m) {
  return sizeof *m + btw_modal_table_bytes(m) + 3 * m->n * m->m * sizeof(double) +
         m->n * (sizeof(double) + sizeof(long)) +
         4 * m->n * sizeof(double) + m->m * (4 * sizeof(double) + sizeof(int)) +
         (m->ncell + 1) * sizeof(long);
}

/* ---- selection and damping ------------------------------------------------ */
int btw_modal_select(btw_ctx *ctx, btw_modal *m, const btw_mode_selection *sel) {
  char *keep = btw_calloc(ctx, m->m, 1);
  if (!keep) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  for (size_t k = 0; k < m->m; k++) keep[k] = 1;
  if (sel->list && sel->n_list) {
    memset(keep, 0, m->m);
    for (size_t i = 0; i < sel->n_list; i++) {
      if (sel->list[i] < 1 || sel->list[i] > m->m) {
        btw_free(keep);
        return btw_fail(ctx, BTW_EINVAL, "mode list: mode %zu does not exist (there are %zu modes)",
                        sel->list[i], m->m);
      }
      keep[sel->list[i] - 1] = 1;
    }
  }
  if (sel->max_frequency_hz > 0)
    for (size_t k = 0; k < m->m; k++)
      if (m->freq_hz[k] > sel->max_frequency_hz) keep[k] = 0;
  size_t n_keep = 0;
  for (size_t k = 0; k < m->m; k++) {
    if (keep[k] && sel->count && n_keep >= sel->count) keep[k] = 0;
    n_keep += keep[k];
  }
  if (n_keep == 0) {
    btw_free(keep);
    return btw_fail(ctx, BTW_EINVAL, "mode selection keeps no mode (of %zu, lowest %g Hz)", m->m,
                    m->freq_hz[0]);
  }
  /* Compact every per-node row of each component in place. */
  size_t rows = m->n * m->nc;
  for (size_t r = 0; r < rows; r++) {
    const double *src = m->table + r * m->m;
    double *dst = m->table + r * n_keep;
    size_t q = 0;
    for (size_t k = 0; k < m->m; k++)
      if (keep[k]) dst[q++] = src[k];
  }
  for (size_t r = 0; r < 3 * m->n; r++) {
    const double *src = m->slopes + r * m->m;
    double *dst = m->slopes + r * n_keep;
    size_t q = 0;
    for (size_t k = 0; k < m->m; k++)
      if (keep[k]) dst[q++] = src[k];
  }
  size_t q = 0;
  for (size_t k = 0; k < m->m; k++)
    if (keep[k]) {
      m->freq_hz[q] = m->freq_hz[k];
      m->omega[q] = m->omega[k];
      m->zeta[q] = m->zeta[k];
      m->type[q] = m->type[k];
      q++;
    }
  m->m = n_keep;
  btw_free(keep);
  return 0;
}

int btw_modal_set_damping(btw_ctx *ctx, btw_modal *m, double ratio) {
  if (!(ratio >= 0 && ratio < 1))
    return btw_fail(ctx, BTW_EINVAL, "damping ratio %g: expected a number in [0, 1)", ratio);
  for (size_t k = 0; k < m->m; k++) m->zeta[k] = ratio;
  return 0;
}

int btw_modal_set_damping_ratios(btw_ctx *ctx, btw_modal *m, const double *z, size_t n) {
  if (n != m->m)
    return btw_fail(ctx, BTW_EINVAL, "%zu damping ratios for %zu modes: expected one per mode", n,
                    m->m);
  for (size_t k = 0; k < n; k++)
    if (!(z[k] >= 0 && z[k] < 1))
      return btw_fail(ctx, BTW_EINVAL, "mode %zu: damping ratio %g: expected a number in [0, 1)",
                      k + 1, z[k]);
  memcpy(m->zeta, z, n * sizeof *z);
  return 0;
}

int btw_modal_set_rayleigh(btw_ctx *ctx, btw_modal *m, double f1, double z1, double f2,
                           double z2) {
  if (!(f1 > 0) || !(f2 > 0) || f1 == f2)
    return btw_fail(ctx, BTW_EINVAL,
                    "Rayleigh damping: frequencies %g and %g Hz: expected two different values > 0",
                    f1, f2);
  if (!(z1 >= 0 && z1 < 1) || !(z2 >= 0 && z2 < 1))
    return btw_fail(ctx, BTW_EINVAL,
                    "Rayleigh damping: ratios %g and %g: expected numbers in [0, 1)", z1, z2);
  double w1 = 2 * M_PI * f1, w2 = 2 * M_PI * f2;
  /* z_i = a0/(2 w_i) + a1 w_i/2, solved for a0, a1. */
  double a1 = 2 * (z2 * w2 - z1 * w1) / (w2 * w2 - w1 * w1);
  double a0 = 2 * z1 * w1 - a1 * w1 * w1;
  for (size_t k = 0; k < m->m; k++) {
    double z = a0 / (2 * m->omega[k]) + a1 * m->omega[k] / 2;
    if (!(z >= 0 && z < 1))
      return btw_fail(ctx, BTW_EINVAL,
                      "Rayleigh damping gives ratio %g for mode %zu (%g Hz): expected [0, 1)", z,
                      k + 1, m->freq_hz[k]);
  }
  for (size_t k = 0; k < m->m; k++)
    m->zeta[k] = a0 / (2 * m->omega[k]) + a1 * m->omega[k] / 2;
  return 0;
}

/* ---- evaluation ----------------------------------------------------------- */
/* Cubic Hermite weights on interval i at t = (x - x_i)/h for the values (hv)
 * and slopes (hs) at nodes i, i+1 — nodal slopes from the data or, for a
 * component without them, the cached stencil slopes; d* are x-derivatives. */
typedef struct weights {
  double hv[2], hs[2], dhv[2], dhs[2];
} weights;

static void make_weights(double t, double h, weights *w) {
  double t2 = t * t, t3 = t2 * t;
  w->hv[0] = 2 * t3 - 3 * t2 + 1, w->hs[0] = (t3 - 2 * t2 + t) * h;
  w->hv[1] = -2 * t3 + 3 * t2, w->hs[1] = (t3 - t2) * h;
  w->dhv[0] = (6 * t2 - 6 * t) / h, w->dhs[0] = 3 * t2 - 4 * t + 1;
  w->dhv[1] = (-6 * t2 + 6 * t) / h, w->dhs[1] = 3 * t2 - 2 * t;
}

/* The node interval holding x and its weights; -1 when x is off the deck.
 * The uniform grid gives the interval without a search from the start. */
static long locate(const btw_modal *m, double x, weights *w) {
  if (!(x >= m->x[0] && x <= m->x[m->n - 1])) return -1;
  size_t c = (size_t)((x - m->x[0]) * m->inv_cell);
  if (c > m->ncell) c = m->ncell;
  long i = m->gi[c];
  while ((size_t)i + 2 < m->n && x > m->x[i + 1]) i++;
  while (i > 0 && x < m->x[i]) i--; /* rounding of the cell index */
  double h = m->x[i + 1] - m->x[i];
  make_weights((x - m->x[i]) / h, h, w);
  return i;
}

/* out[k] += scale * (interpolated component c), for derivative or value. */
/* BTW_HOT (core.h): built for baseline x86-64 and x86-64-v3. */
static void interpolate(const btw_modal *m, const weights *w, long i, int c, int deriv, double scale, int add,
                        double *restrict out);
static void accumulate(const btw_modal *m, const weights *w, long i, int c, int deriv,
                       double scale, double *restrict out) {
  interpolate(m, w, i, c, deriv, scale, 1, out);
}

/* out[k] (+)= scale * (interpolated component c or its slope): add = 0 sets. */
BTW_HOT static void interpolate(const btw_modal *m, const weights *w, long i, int c, int deriv, double scale, int add,
                        double *restrict out) {
  const size_t M = m->m, nc = m->nc;
  const int cs = m->col[c + 3]; /* slope column of W, V, T, or -1: the cache */
  const double *hv = deriv ? w->dhv : w->hv, *hs = deriv ? w->dhs : w->hs;
  /* both nodes in one pass over the modes */
  const double *rv0 = m->table + ((size_t)i * nc + (size_t)m->col[c]) * M, *rv1 = rv0 + nc * M;
  const double *rs0 = cs >= 0 ? m->table + ((size_t)i * nc + (size_t)cs) * M
                              : m->slopes + ((size_t)i * 3 + (size_t)c) * M;
  const double *rs1 = rs0 + (cs >= 0 ? nc : 3) * M;
  const double a0 = scale * hv[0], b0 = scale * hs[0], a1 = scale * hv[1], b1 = scale * hs[1];
  if (add)
    for (size_t k = 0; k < M; k++) out[k] += a0 * rv0[k] + b0 * rs0[k] + a1 * rv1[k] + b1 * rs1[k];
  else
    for (size_t k = 0; k < M; k++) out[k] = a0 * rv0[k] + b0 * rs0[k] + a1 * rv1[k] + b1 * rs1[k];
}

int btw_modal_eval_components(const btw_modal *m, double x, double *rows) {
  size_t M = m->m;
  weights w;
  long i = locate(m, x, &w);
  if (i < 0) {
    memset(rows, 0, 6 * M * sizeof *rows);
    return 0;
  }
  for (int c = 0; c < 3; c++) {
    interpolate(m, &w, i, c, 0, 1.0, 0, rows + (size_t)c * M);
    interpolate(m, &w, i, c, 1, 1.0, 0, rows + (size_t)(3 + c) * M);
  }
  return 1;
}

int btw_modal_eval(const btw_modal *m, double x, double e, double *w_row, double *v_row,
                   double *dw_row) {
  size_t M = m->m;
  if (w_row) memset(w_row, 0, M * sizeof *w_row);
  if (v_row) memset(v_row, 0, M * sizeof *v_row);
  if (dw_row) memset(dw_row, 0, M * sizeof *dw_row);
  weights w;
  long i = locate(m, x, &w);
  if (i < 0) return 0;
  if (w_row) {
    accumulate(m, &w, i, 0, 0, 1.0, w_row);
    if (e != 0) accumulate(m, &w, i, 2, 0, e, w_row);
  }
  if (v_row) accumulate(m, &w, i, 1, 0, 1.0, v_row);
  if (dw_row) {
    accumulate(m, &w, i, 0, 1, 1.0, dw_row);
    if (e != 0) accumulate(m, &w, i, 2, 1, e, dw_row);
  }
  return 1;
}

int btw_modal_eval_wvt(const btw_modal *m, double x, double *w_row, double *v_row,
                       double *theta_row) {
  size_t M = m->m;
  double *rows[3] = {w_row, v_row, theta_row};
  for (int c = 0; c < 3; c++)
    if (rows[c]) memset(rows[c], 0, M * sizeof(double));
  weights w;
  long i = locate(m, x, &w);
  if (i < 0) return 0;
  for (int c = 0; c < 3; c++)
    if (rows[c]) accumulate(m, &w, i, c, 0, 1.0, rows[c]);
  return 1;
}

/* The running surface sits at height h above the shear centre and lateral
 * offset e: a deck rotation θ about x moves it by θ × (0, e, h) = (0, −hθ, eθ),
 * so the lateral row is v − hθ and the vertical row w + eθ; the slopes follow
 * the same combination (for the convective rates V·d/dx). */
int btw_modal_eval_surface(const btw_modal *m, double x, double e, double h, double *w_row,
                           double *v_row, double *dw_row, double *dv_row) {
  size_t M = m->m;
  double *rows[4] = {w_row, v_row, dw_row, dv_row};
  for (int r = 0; r < 4; r++)
    if (rows[r]) memset(rows[r], 0, M * sizeof(double));
  weights w;
  long i = locate(m, x, &w);
  if (i < 0) return 0;
  for (int deriv = 0; deriv < 2; deriv++) {
    double *wr = rows[2 * deriv], *vr = rows[2 * deriv + 1];
    if (wr) {
      accumulate(m, &w, i, 0, deriv, 1.0, wr);
      if (e != 0) accumulate(m, &w, i, 2, deriv, e, wr);
    }
    if (vr) {
      accumulate(m, &w, i, 1, deriv, 1.0, vr);
      if (h != 0) accumulate(m, &w, i, 2, deriv, -h, vr);
    }
  }
  return 1;
}

void btw_modal_force(const btw_modal *m, const double *w_row, const double *v_row, double fz,
                     double fy, double *f_modal) {
  size_t M = m->m;
  if (v_row && fy != 0)
    for (size_t k = 0; k < M; k++) f_modal[k] += fz * w_row[k] + fy * v_row[k];
  else
    for (size_t k = 0; k < M; k++) f_modal[k] += fz * w_row[k];
}

int btw_modal_eval_comp(const btw_modal *m, double x, unsigned comp, int deriv, double *row) {
  size_t M = m->m;
  memset(row, 0, M * sizeof *row);
  int c = btw_comp_index_(comp);
  if (c < 0 || c > 2) return 0;
  weights w;
  long i = locate(m, x, &w);
  if (i < 0) return 0;
  accumulate(m, &w, i, c, deriv != 0, 1.0, row);
  return 1;
}
