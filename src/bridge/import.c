/* import.c — modes from the node and mode tables FE programs export.
 *
 * Three plain tables (whitespace, comma or semicolon separated; numbers may
 * carry Fortran 'D' exponents; lines whose first field is not a number —
 * headers, '#', '!' comments — are skipped; a UTF-8 byte-order mark too):
 *   nodes:  id X Y Z                          (2-D: id X Y)
 *   modes:  mode node UX UY UZ RX RY RZ       (2-D: mode node UX UY RZ)
 *   freqs:  mode f_Hz [modal_mass [damping_ratio]]
 * FE axes map to btwsim's (x along the deck, y left, z up) by a signed
 * permutation ("X", "-Z", …); rotations map like vectors times the mapping's
 * determinant (they are pseudo-vectors).  A 2-D model is one vertical plane:
 * its two axes feed x and z, its one rotation (about the plane's normal) is
 * the slope dw/dx times the mapping's determinant.  Lengths and masses are
 * converted from the model's units (length_unit_m, mass_unit_kg).  The deck
 * line is a list of node ids or the nodes on a line y = deck_y, z = deck_z.
 * Shapes that are not mass-normalised are scaled by 1/√(modal mass); whether
 * they are must be stated unless the frequency table gives the modal masses;
 * with the deck's mass per metre the deck's share of each modal mass is
 * checked (it cannot exceed 1 for mass-normalised shapes).  Every message
 * about a node names its FE id.  docs/bridge.md shows the ANSYS and OpenSees
 * commands that write these tables.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_impl.h"

void btw_import_defaults(btw_import_opts *o) {
  memset(o, 0, sizeof *o);
  o->axis[0] = "X", o->axis[1] = "Y", o->axis[2] = "Z";
  o->tol = 1e-3;
  o->mass_normalised = -1; /* not stated: the frequency table must give the modal masses */
  o->radius_m = 1.0;
  o->dimensions = 3;
  o->length_unit_m = 1.0;
  o->mass_unit_kg = 1.0;
}

/* A mass-normalised mode's deck share ∫(m(w² + v²) + I θ²) dx can reach 1
 * only when all its mass is in the deck; the trapezoid rule over coarse deck
 * nodes can overestimate it (by up to 2 when the nodes sit on the crests),
 * so only a share above this is taken as shapes not mass-normalised. */
#define DECK_SHARE_MAX 2.0

/* Node ids: whole numbers in [1, ID_MAX] (FE programs' ids are positive;
 * the bound keeps every conversion to long exact). */
#define ID_MAX 1e9

typedef struct table {
  size_t rows, cols_max;
  double *v;   /* rows × 8 */
  int *nf;     /* fields per row */
  long *line;  /* source line per row */
} table;

static void table_free(table *t) {
  btw_free(t->v), btw_free(t->nf), btw_free(t->line);
  memset(t, 0, sizeof *t);
}

/* strtod, also with a Fortran exponent (1.5D-3, 2.0d+01). */
static int number(const char *tok, double *v) {
  char *end;
  errno = 0;
  *v = strtod(tok, &end);
  if (end != tok && *end == 0) return 1;
  if (end == tok || (*end != 'D' && *end != 'd') || strlen(tok) >= 64) return 0;
  char b[64];
  snprintf(b, sizeof b, "%s", tok);
  b[end - tok] = 'e';
  *v = strtod(b, &end);
  return end != b && *end == 0;
}

/* Read every numeric row (at most 8 fields kept). */
static int read_table(btw_ctx *ctx, const char *path, const char *what, table *t) {
  memset(t, 0, sizeof *t);
  if (!path) return btw_fail(ctx, BTW_EINVAL, "import: no %s file given", what);
  char name[64], q[64];
  snprintf(name, sizeof name, "the %s table", what);
  btw_lines in;
  int rc = btw_lines_open(ctx, &in, path, name, BTW_LINES_BOM);
  if (rc) return rc;
  size_t rcap = 0;
  char *p;
  while ((p = btw_lines_next(&in))) {
    char *tok, *save = NULL;
    double vals[8];
    int n = 0, numeric_first = 0;
    for (; (tok = strtok_r(p, " \t\r\n,;", &save)); p = NULL) {
      double v;
      int ok = number(tok, &v);
      if (n == 0) {
        if (!ok) break; /* header or comment line */
        numeric_first = 1;
      } else if (!ok) {
        rc = btw_lines_fail(&in, "field %d '%s' is not a number", n + 1,
                            btw_quote(q, sizeof q, tok, BTW_QUOTE_MAX));
        goto done;
      }
      if (!isfinite(v)) {
        rc = btw_lines_fail(&in, "field %d '%s' is not a finite number", n + 1,
                            btw_quote(q, sizeof q, tok, BTW_QUOTE_MAX));
        goto done;
      }
      if (n < 8) vals[n] = v;
      n++;
    }
    if (!numeric_first) continue;
    if (t->rows == rcap) {
      rcap = rcap ? 2 * rcap : 256;
      double *v = btw_realloc(ctx, t->v, rcap * 8 * sizeof *v);
      int *nf = btw_realloc(ctx, t->nf, rcap * sizeof *nf);
      long *li = btw_realloc(ctx, t->line, rcap * sizeof *li);
      if (v) t->v = v;
      if (nf) t->nf = nf;
      if (li) t->line = li;
      if (!v || !nf || !li) {
        rc = btw_fail(ctx, BTW_ENOMEM, "%s: out of memory", path);
        goto done;
      }
    }
    memcpy(t->v + 8 * t->rows, vals, sizeof(double) * (size_t)(n < 8 ? n : 8));
    t->nf[t->rows] = n;
    t->line[t->rows] = in.lineno;
    t->rows++;
  }
  rc = btw_lines_error(&in); /* a read that failed is not the end of the table */
done:
  btw_lines_close(&in);
  if (rc) table_free(t);
  return rc;
}

/* Signed permutation P: btwsim component i = sign[i] * FE component src[i].
 * 2-D: FE axes X, Y feed btwsim x, z (src[1] = -1, y gets nothing). */
static int parse_axes(btw_ctx *ctx, const btw_import_opts *o, int src[3], double sign[3],
                      double *det) {
  int two = o->dimensions == 2, used = 0;
  const char *const def[3] = {"X", "Y", "Z"};
  const char *given[3];
  for (int i = 0; i < 3; i++) given[i] = o->axis[i] ? o->axis[i] : def[i];
  for (int i = 0; i < (two ? 2 : 3); i++) {
    const char *a = given[i];
    double sg = 1;
    if (*a == '-' || *a == '+') sg = *a == '-' ? -1 : 1, a++;
    int c = (*a == 'X' || *a == 'x') ? 0 : (*a == 'Y' || *a == 'y') ? 1 : (*a == 'Z' || *a == 'z') ? 2 : -1;
    if (c < 0 || a[1] || (used >> c) & 1 || (two && c == 2)) {
      if (two)
        return btw_fail(ctx, BTW_EINVAL,
                        "axis mapping '%s %s' of a 2-D model: expected X and Y once each (feeding x "
                        "and z), optionally with '-'",
                        given[0], given[1]);
      return btw_fail(ctx, BTW_EINVAL,
                      "axis mapping '%s %s %s': expected each of X, Y, Z once, optionally with '-'",
                      given[0], given[1], given[2]);
    }
    used |= 1 << c;
    int to = two && i == 1 ? 2 : i; /* 2-D: the second FE axis feeds z */
    src[to] = c, sign[to] = sg;
  }
  if (two) {
    src[1] = -1, sign[1] = 0;
    /* the in-plane rotation's sign under the mapping (x, z) <- (±A, ±B) */
    *det = sign[0] * sign[2] * (src[0] < src[2] ? 1 : -1);
    return 0;
  }
  int inv = 0;
  for (int i = 0; i < 3; i++)
    for (int j = i + 1; j < 3; j++) inv += src[i] > src[j];
  *det = (inv % 2 ? -1 : 1) * sign[0] * sign[1] * sign[2];
  return 0;
}

/* Node ids of FE programs can be large and sparse: map them through a
 * sorted array of (id, value) pairs and binary search. */
typedef struct idpair {
  long id, val;
} idpair;

static int cmp_id(const void *a, const void *b) {
  const idpair *x = a, *y = b;
  if (x->id != y->id) return x->id < y->id ? -1 : 1;
  return (x->val > y->val) - (x->val < y->val);
}

static long id_find(const idpair *map, size_t n, long id) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (map[mid].id < id) lo = mid + 1;
    else hi = mid;
  }
  return lo < n && map[lo].id == id ? map[lo].val : -1;
}

static int cmp_x(const void *a, const void *b) {
  const double *x = a, *y = b;
  if (x[0] != y[0]) return (x[0] > y[0]) - (x[0] < y[0]);
  return (x[1] > y[1]) - (x[1] < y[1]); /* equal x: by id, so messages are reproducible */
}

static int whole_id(double v) { return v >= 1 && v <= ID_MAX && v == floor(v); }

int btw_modal_import(btw_ctx *ctx, const btw_import_opts *o, btw_modal **out) {
  *out = NULL;
  int src[3];
  double sign[3] = {1, 1, 1}, det = 1;
  if (o->dimensions != 2 && o->dimensions != 3)
    return btw_fail(ctx, BTW_EINVAL, "import: %d dimensions: expected 2 (one vertical plane) or 3",
                    o->dimensions);
  if (!(o->length_unit_m > 0) || !isfinite(o->length_unit_m) || !(o->mass_unit_kg > 0) ||
      !isfinite(o->mass_unit_kg))
    return btw_fail(ctx, BTW_EINVAL, "import: length unit %g m, mass unit %g kg: expected numbers > 0",
                    o->length_unit_m, o->mass_unit_kg);
  int rc = parse_axes(ctx, o, src, sign, &det);
  if (rc) return rc;
  const int two = o->dimensions == 2;
  const int nf_nodes = two ? 3 : 4, nf_modes = two ? 5 : 8;
  const double L = o->length_unit_m, Mu = o->mass_unit_kg;
  table tn, tm, tf;
  memset(&tm, 0, sizeof tm), memset(&tf, 0, sizeof tf);
  if ((rc = read_table(ctx, o->nodes_file, "nodes", &tn))) return rc;
  double *deck = NULL, *tab = NULL, *freq = NULL, *zeta = NULL, *x = NULL, *scale = NULL;
  double *energy = NULL;
  int *type = NULL;
  idpair *slot = NULL, *deck_pos = NULL;
  char *seen = NULL;
  size_t nd = 0, nm = 0;
  for (size_t r = 0; r < tn.rows; r++) {
    if (tn.nf[r] != nf_nodes) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: %d fields: expected '%s'", o->nodes_file, tn.line[r],
                    tn.nf[r], two ? "id X Y" : "id X Y Z");
      goto done;
    }
    double id = tn.v[8 * r];
    if (!whole_id(id)) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: node id %g: expected a whole number in [1, %g]",
                    o->nodes_file, tn.line[r], id, ID_MAX);
      goto done;
    }
  }
  /* id -> row of the node table */
  slot = btw_malloc(ctx, (tn.rows ? tn.rows : 1) * sizeof *slot);
  if (!slot) {
    rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t r = 0; r < tn.rows; r++) slot[r].id = (long)tn.v[8 * r], slot[r].val = (long)r;
  qsort(slot, tn.rows, sizeof *slot, cmp_id);
  for (size_t r = 1; r < tn.rows; r++)
    if (slot[r].id == slot[r - 1].id) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: node %ld appears twice", o->nodes_file,
                    tn.line[slot[r].val], slot[r].id);
      goto done;
    }
  /* the deck line: rows of (x, node id), by x */
  size_t deck_cap = tn.rows > o->n_deck ? tn.rows : o->n_deck; /* listed ids may repeat */
  deck = btw_malloc(ctx, (deck_cap ? deck_cap : 1) * 2 * sizeof *deck);
  if (!deck) {
    rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t r = 0; r < tn.rows && !o->n_deck; r++) {
    double g[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++)
      if (src[i] >= 0) g[i] = sign[i] * tn.v[8 * r + 1 + src[i]] * L;
    int on = (two || fabs(g[1] - o->deck_y) <= o->tol) && fabs(g[2] - o->deck_z) <= o->tol;
    if (on) deck[2 * nd] = g[0] - o->x_origin, deck[2 * nd + 1] = tn.v[8 * r], nd++;
  }
  if (o->n_deck) {
    for (size_t i = 0; i < o->n_deck; i++) {
      long id = o->deck_nodes[i];
      long row = id_find(slot, tn.rows, id);
      if (row < 0) {
        rc = btw_fail(ctx, BTW_EINVAL, "deck node %ld is not in %s", id, o->nodes_file);
        goto done;
      }
      size_t r = (size_t)row;
      deck[2 * nd] = sign[0] * tn.v[8 * r + 1 + src[0]] * L - o->x_origin;
      deck[2 * nd + 1] = (double)id;
      nd++;
    }
  } else {
    qsort(deck, nd, 2 * sizeof *deck, cmp_x);
  }
  if (nd < 2) {
    if (two)
      rc = btw_fail(ctx, BTW_EINVAL,
                    "deck line: %zu nodes of %s lie at z = %g (within %g m): expected at least 2", nd,
                    o->nodes_file, o->deck_z, o->tol);
    else
      rc = btw_fail(ctx, BTW_EINVAL,
                    "deck line: %zu nodes of %s lie at y = %g, z = %g (within %g m): expected at "
                    "least 2",
                    nd, o->nodes_file, o->deck_y, o->deck_z, o->tol);
    goto done;
  }
  /* x must increase along the deck line: say which FE nodes break it */
  for (size_t j = 1; j < nd; j++)
    if (!(deck[2 * j] > deck[2 * j - 2])) {
      long a = (long)deck[2 * j - 1], b = (long)deck[2 * j + 1];
      if (o->n_deck && deck[2 * j] < deck[2 * j - 2])
        rc = btw_fail(ctx, BTW_EINVAL,
                      "deck nodes: node %ld (x = %.9g m) comes after node %ld (x = %.9g m): list "
                      "the deck nodes in order along the deck, x increasing",
                      b, deck[2 * j], a, deck[2 * j - 2]);
      else
        rc = btw_fail(ctx, BTW_EINVAL,
                      "deck nodes %ld and %ld are both at x = %.9g m: the deck line needs one node "
                      "per x (give deckNodes, or a tolerance that selects one line)",
                      a, b, deck[2 * j]);
      goto done;
    }
  /* frequencies */
  if ((rc = read_table(ctx, o->freqs_file, "frequency", &tf))) goto done;
  nm = tf.rows;
  if (nm == 0) {
    rc = btw_fail(ctx, BTW_EINVAL, "%s: no mode: expected rows 'mode f_Hz [modal_mass [damping]]'",
                  o->freqs_file);
    goto done;
  }
  freq = btw_malloc(ctx, nm * sizeof *freq), zeta = btw_malloc(ctx, nm * sizeof *zeta);
  scale = btw_malloc(ctx, nm * sizeof *scale);
  if (!freq || !zeta || !scale) {
    rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t k = 0; k < nm; k++) {
    const double *v = tf.v + 8 * k;
    long ln = tf.line[k];
    if (tf.nf[k] < 2 || tf.nf[k] > 4) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: %d fields: expected 'mode f_Hz [modal_mass [damping]]'",
                    o->freqs_file, ln, tf.nf[k]);
      goto done;
    }
    if (v[0] != (double)(k + 1)) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: mode %g: expected mode %zu (modes numbered 1, 2, … in order)",
                    o->freqs_file, ln, v[0], k + 1);
      goto done;
    }
    freq[k] = v[1];
    if (!(v[1] > 0)) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: mode %zu: frequency %g Hz: expected a number > 0",
                    o->freqs_file, ln, k + 1, v[1]);
      goto done;
    }
    /* shapes in the model's units, φᵀMφ = m_k: in SI φ·L/√(Mu·m_k) (translations) */
    scale[k] = 1 / sqrt(Mu);
    if (tf.nf[k] >= 3) {
      if (!(v[2] > 0)) {
        rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: mode %zu: modal mass %g: expected a number > 0",
                      o->freqs_file, ln, k + 1, v[2]);
        goto done;
      }
      if (o->mass_normalised > 0 && fabs(v[2] - 1) > 1e-6) {
        rc = btw_fail(ctx, BTW_EINVAL,
                      "%s:%ld: mode %zu: modal mass %g, but the shapes are declared "
                      "mass-normalised (modal mass 1)",
                      o->freqs_file, ln, k + 1, v[2]);
        goto done;
      }
      scale[k] = 1 / sqrt(v[2] * Mu);
    } else if (o->mass_normalised == 0) {
      rc = btw_fail(ctx, BTW_EINVAL,
                    "%s:%ld: mode %zu: the shapes are not mass-normalised and no modal mass is "
                    "given: add it as column 3 or declare the shapes mass-normalised",
                    o->freqs_file, ln, k + 1);
      goto done;
    } else if (o->mass_normalised < 0) {
      rc = btw_fail(ctx, BTW_EINVAL,
                    "%s:%ld: mode %zu: no modal mass is given, and whether the shapes are "
                    "mass-normalised is not stated: add the modal masses as column 3, or state "
                    "massNormalised=\"true\" (or \"false\")",
                    o->freqs_file, ln, k + 1);
      goto done;
    }
    zeta[k] = tf.nf[k] >= 4 ? v[3] : o->damping;
  }
  /* mode shapes at the deck nodes */
  if ((rc = read_table(ctx, o->modes_file, "mode", &tm))) goto done;
  int slopes = o->rotations_are_slopes != 0;
  size_t nc = slopes ? (two ? 4 : 5) : 3;
  tab = btw_calloc(ctx, nd * nc * nm, sizeof *tab);
  x = btw_malloc(ctx, nd * sizeof *x);
  seen = btw_calloc(ctx, nd * nm, 1);
  deck_pos = btw_malloc(ctx, nd * sizeof *deck_pos);
  energy = btw_calloc(ctx, 6 * nm, sizeof *energy); /* Σw², Σv², Σ(rθ)², Σu², deck max, all max */
  type = btw_malloc(ctx, nm * sizeof *type);
  if (!tab || !x || !seen || !deck_pos || !energy || !type) {
    rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
    goto done;
  }
  for (size_t j = 0; j < nd; j++) {
    x[j] = deck[2 * j];
    deck_pos[j].id = (long)deck[2 * j + 1], deck_pos[j].val = (long)j;
  }
  qsort(deck_pos, nd, sizeof *deck_pos, cmp_id);
  for (size_t j = 1; j < nd; j++)
    if (deck_pos[j].id == deck_pos[j - 1].id) {
      rc = btw_fail(ctx, BTW_EINVAL, "deck node %ld is listed twice", deck_pos[j].id);
      goto done;
    }
  const double r_t = o->radius_m > 0 ? o->radius_m : 1.0;
  for (size_t r = 0; r < tm.rows && !rc; r++) {
    const double *v = tm.v + 8 * r;
    long ln = tm.line[r];
    if (tm.nf[r] != nf_modes) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: %d fields: expected '%s'", o->modes_file, ln,
                    tm.nf[r], two ? "mode node UX UY ROTZ" : "mode node UX UY UZ RX RY RZ");
      break;
    }
    if (v[0] < 1 || v[0] > (double)nm || v[0] != floor(v[0])) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: mode %g: expected 1 to %zu (the frequency table)",
                    o->modes_file, ln, v[0], nm);
      break;
    }
    if (!whole_id(v[1]) || id_find(slot, tn.rows, (long)v[1]) < 0) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: node %g is not in %s", o->modes_file, ln, v[1],
                    o->nodes_file);
      break;
    }
    long id = (long)v[1];
    size_t k = (size_t)v[0] - 1;
    double u[3] = {0, 0, 0}, rt[3] = {0, 0, 0};
    if (two) {
      /* (UX, UY) feed x, z through the mapping; ROTZ is the in-plane slope */
      const double g[2] = {v[2], v[3]};
      u[0] = sign[0] * g[src[0]] * L * scale[k];
      u[2] = sign[2] * g[src[2]] * L * scale[k];
      rt[1] = -det * v[4] * scale[k]; /* btwsim ry = −dw/dx */
    } else {
      for (int i = 0; i < 3; i++) {
        u[i] = sign[i] * v[2 + src[i]] * L * scale[k];
        rt[i] = det * sign[i] * v[5 + src[i]] * scale[k];
      }
    }
    double *en = energy + 6 * k;
    en[5] = fmax(en[5], fmax(fabs(u[0]), fmax(fabs(u[1]), fabs(u[2]))));
    long j = id_find(deck_pos, nd, id);
    if (j < 0) continue;
    if (seen[(size_t)j * nm + k]) {
      rc = btw_fail(ctx, BTW_EINVAL, "%s:%ld: mode %zu, node %ld appears twice", o->modes_file, ln,
                    k + 1, id);
      break;
    }
    seen[(size_t)j * nm + k] = 1;
    double *row = tab + (size_t)j * nc * nm;
    row[0 * nm + k] = u[2], row[1 * nm + k] = u[1], row[2 * nm + k] = rt[0];
    if (slopes) {
      row[3 * nm + k] = -rt[1];
      if (!two) row[4 * nm + k] = rt[2];
    }
    en[0] += u[2] * u[2], en[1] += u[1] * u[1], en[2] += r_t * r_t * rt[0] * rt[0];
    en[3] += u[0] * u[0];
    en[4] = fmax(en[4], fmax(fmax(fabs(u[0]), fabs(u[1])), fmax(fabs(u[2]), fabs(r_t * rt[0]))));
  }
  if (rc) goto done;
  for (size_t k = 0; k < nm; k++)
    for (size_t j = 0; j < nd; j++)
      if (!seen[j * nm + k]) {
        rc = btw_fail(ctx, BTW_EINVAL, "%s: mode %zu has no row for deck node %ld", o->modes_file,
                      k + 1, (long)deck[2 * j + 1]);
        goto done;
      }
  /* Mode types as for a generated model: the dominant deck component, or
   * `other` when the deck moves less than 10 % of the largest translation. */
  for (size_t k = 0; k < nm; k++) {
    const double *en = energy + 6 * k;
    int best = 0;
    for (int c = 1; c < 4; c++)
      if (en[c] > en[best]) best = c;
    type[k] = en[4] < 0.1 * en[5] ? BTW_MODE_OTHER : best;
  }
  /* The deck's share of each modal mass, when the deck mass is known. */
  if (o->deck_mass > 0 || o->deck_mass_inertia > 0) {
    double worst = 0;
    size_t kw = 0;
    for (size_t k = 0; k < nm; k++) {
      double e = 0;
      for (size_t j = 0; j + 1 < nd; j++) {
        double h = x[j + 1] - x[j], s = 0;
        for (size_t q = j; q <= j + 1; q++) {
          const double *row = tab + q * nc * nm;
          double w = row[k], vv = row[nm + k], t = row[2 * nm + k];
          s += o->deck_mass * (w * w + vv * vv) + o->deck_mass_inertia * t * t;
        }
        e += 0.5 * h * s;
      }
      if (e > worst) worst = e, kw = k;
    }
    if (worst > DECK_SHARE_MAX) {
      rc = btw_fail(ctx, BTW_EINVAL,
                    "%s: mode %zu: the deck alone carries a modal mass of %.4g kg (deck mass %g "
                    "kg/m, mass inertia %g kg·m²/m over the deck line), more than the 1 kg of a "
                    "mass-normalised mode: the shapes are not mass-normalised (give the modal "
                    "masses and massNormalised=\"false\"), or check the units and deckMass",
                    o->modes_file, kw + 1, worst, o->deck_mass, o->deck_mass_inertia);
      goto done;
    }
    if (worst < 1e-3)
      btw_warn(ctx,
               "%s: the deck carries at most %.3g kg of any mode's 1 kg modal mass (deck mass %g "
               "kg/m): are the shapes and lengths in the units stated?",
               o->modes_file, worst, o->deck_mass);
  }
  {
    unsigned comps = BTW_COMP_WVT | (slopes ? BTW_COMP_DW | (two ? 0u : (unsigned)BTW_COMP_DV) : 0u);
    btw_modal_spec s = {.n_nodes = nd, .n_modes = nm, .comps = comps, .x = x, .table = tab,
                        .freq_hz = freq, .damping = zeta, .type = type, .radius_m = o->radius_m};
    rc = btw_modal_create(ctx, &s, "import", out);
  }
done:
  table_free(&tn), table_free(&tm), table_free(&tf);
  btw_free(deck), btw_free(tab), btw_free(freq), btw_free(zeta), btw_free(x), btw_free(scale), btw_free(slot), btw_free(seen);
  btw_free(deck_pos), btw_free(energy), btw_free(type);
  return rc;
}
