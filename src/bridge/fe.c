/* fe.c — a 3-D frame finite-element model: nodes, beams (Euler–Bernoulli or
 * Timoshenko), stay cables (truss with Ernst's equivalent modulus), rigid
 * links, springs, supports, point masses; numbering and sparse assembly.
 *
 * Element matrices: Przemieniecki, "Theory of Matrix Structural Analysis"
 * (1968), §5.6 (stiffness with shear deformation Φ = 12EI/(κGAL²)) and
 * §11.3 (consistent mass of the Euler–Bernoulli beam, also used for the
 * Timoshenko element — rotary inertia and shear in the mass are neglected).
 * Lumped mass: HRZ diagonal scaling (Hinton, Rock & Zienkiewicz 1976), which
 * gives mL/2 per translation and mL³/78 per bending rotation.  Ernst (1965):
 * E_eq = E / (1 + (γ l_h)² E / (12 σ³)).
 *
 * Invariants: DOF order per node ux uy uz rx ry rz (global axes); a slave
 * node (rigid link) has no equations of its own and no support; K and M are
 * stored as the upper triangle of one compressed-column pattern (CHOLMOD
 * stype = +1).  Numbering and assembly are redone when the model changes.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_impl.h"

#define GROW(ctx, arr, n, cap)                                                \
  do {                                                                        \
    if ((n) == (cap)) {                                                       \
      size_t nc_ = (cap) ? 2 * (cap) : 16;                                    \
      void *p_ = btw_realloc(ctx, (arr), nc_ * sizeof *(arr));                         \
      if (!p_) return btw_fail((ctx), BTW_ENOMEM, "out of memory");           \
      (arr) = p_;                                                             \
      (cap) = nc_;                                                            \
    }                                                                         \
  } while (0)

static void invalidate(btw_fe *fe) {
  fe->numbered = 0;
  btw_free(fe->eq), fe->eq = NULL;
  btw_free(fe->cp), fe->cp = NULL;
  btw_free(fe->ri), fe->ri = NULL;
  btw_free(fe->kv), fe->kv = NULL;
  btw_free(fe->mv), fe->mv = NULL;
}

int btw_fe_create(btw_ctx *ctx, int mass_kind, btw_fe **out) {
  *out = btw_calloc(ctx, 1, sizeof **out);
  if (!*out) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  (*out)->mass_kind = mass_kind;
  (*out)->deck_radius = 1.0;
  return 0;
}

void btw_fe_destroy(btw_fe *fe) {
  if (!fe) return;
  invalidate(fe);
  btw_free(fe->xyz);
  btw_free(fe->fixed);
  btw_free(fe->master);
  btw_free(fe->pmass);
  btw_free(fe->beams);
  btw_free(fe->cables);
  btw_free(fe->springs);
  btw_free(fe->deck);
  btw_free(fe);
}

long btw_fe_node(btw_ctx *ctx, btw_fe *fe, double x, double y, double z) {
  if (!isfinite(x) || !isfinite(y) || !isfinite(z))
    return btw_fail(ctx, BTW_EINVAL, "node (%g, %g, %g): coordinates must be finite", x, y, z);
  if (fe->n_nodes == fe->cap_nodes) {
    size_t nc = fe->cap_nodes ? 2 * fe->cap_nodes : 64;
    double *a = btw_realloc(ctx, fe->xyz, 3 * nc * sizeof *a);
    if (a) fe->xyz = a;
    unsigned *b = btw_realloc(ctx, fe->fixed, nc * sizeof *b);
    if (b) fe->fixed = b;
    long *c = btw_realloc(ctx, fe->master, nc * sizeof *c);
    if (c) fe->master = c;
    double *d = btw_realloc(ctx, fe->pmass, 4 * nc * sizeof *d);
    if (d) fe->pmass = d;
    if (!a || !b || !c || !d) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
    fe->cap_nodes = nc;
  }
  size_t i = fe->n_nodes++;
  fe->xyz[3 * i] = x, fe->xyz[3 * i + 1] = y, fe->xyz[3 * i + 2] = z;
  fe->fixed[i] = 0;
  fe->master[i] = -1;
  memset(fe->pmass + 4 * i, 0, 4 * sizeof(double));
  invalidate(fe);
  return (long)i;
}

static int check_node(btw_ctx *ctx, const btw_fe *fe, long n) {
  if (n < 0 || (size_t)n >= fe->n_nodes)
    return btw_fail(ctx, BTW_EINVAL, "node %ld does not exist (the model has %zu nodes)", n,
                    fe->n_nodes);
  return 0;
}

static double dist(const btw_fe *fe, long a, long b) {
  const double *p = fe->xyz + 3 * a, *q = fe->xyz + 3 * b;
  return sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) +
              (q[2] - p[2]) * (q[2] - p[2]));
}

long btw_fe_beam(btw_ctx *ctx, btw_fe *fe, long n1, long n2, const btw_section *s,
                 const double *up) {
  int rc;
  if ((rc = check_node(ctx, fe, n1)) || (rc = check_node(ctx, fe, n2))) return rc;
  if (!(dist(fe, n1, n2) > 0))
    return btw_fail(ctx, BTW_EINVAL, "beam %ld-%ld: the nodes coincide", n1, n2);
  if (!(s->E > 0) || !(s->G > 0) || !(s->A > 0) || !(s->Iy > 0) || !(s->Iz > 0) || !(s->J > 0))
    return btw_fail(ctx, BTW_EINVAL, "beam %ld-%ld: E, G, A, Iy, Iz and J must be > 0", n1, n2);
  if (!(s->mass >= 0) || !(s->mass_inertia >= 0) || !(s->Ay >= 0) || !(s->Az >= 0))
    return btw_fail(ctx, BTW_EINVAL,
                    "beam %ld-%ld: mass, mass inertia and shear areas must be >= 0", n1, n2);
  GROW(ctx, fe->beams, fe->n_beams, fe->cap_beams);
  fe_beam *b = &fe->beams[fe->n_beams];
  b->n1 = n1, b->n2 = n2, b->s = *s;
  const double *p = fe->xyz + 3 * n1, *q = fe->xyz + 3 * n2;
  double L = dist(fe, n1, n2), ex = (q[0] - p[0]) / L, ey = (q[1] - p[1]) / L,
         ez = (q[2] - p[2]) / L;
  if (up) memcpy(b->up, up, sizeof b->up);
  else if (fabs(ez) > 0.99) b->up[0] = 1, b->up[1] = 0, b->up[2] = 0;
  else b->up[0] = 0, b->up[1] = 0, b->up[2] = 1;
  double cx = b->up[1] * ez - b->up[2] * ey, cy = b->up[2] * ex - b->up[0] * ez,
         cz = b->up[0] * ey - b->up[1] * ex;
  if (sqrt(cx * cx + cy * cy + cz * cz) < 1e-6)
    return btw_fail(ctx, BTW_EINVAL, "beam %ld-%ld: the 'up' vector is parallel to the beam", n1,
                    n2);
  invalidate(fe);
  return (long)fe->n_beams++;
}

long btw_fe_cable(btw_ctx *ctx, btw_fe *fe, long n1, long n2, double E, double A, double mass,
                  double sigma, double gamma) {
  int rc;
  if ((rc = check_node(ctx, fe, n1)) || (rc = check_node(ctx, fe, n2))) return rc;
  double L = dist(fe, n1, n2);
  if (!(L > 0)) return btw_fail(ctx, BTW_EINVAL, "cable %ld-%ld: the nodes coincide", n1, n2);
  if (!(E > 0) || !(A > 0) || !(mass >= 0) || !(sigma >= 0) || !(gamma >= 0))
    return btw_fail(ctx, BTW_EINVAL,
                    "cable %ld-%ld: E, A must be > 0 and mass, stress, weight density >= 0", n1,
                    n2);
  GROW(ctx, fe->cables, fe->n_cables, fe->cap_cables);
  const double *p = fe->xyz + 3 * n1, *q = fe->xyz + 3 * n2;
  double lh = hypot(q[0] - p[0], q[1] - p[1]);
  double e_eq = E;
  if (sigma > 0) e_eq = E / (1 + (gamma * lh) * (gamma * lh) * E / (12 * sigma * sigma * sigma));
  fe_cable *c = &fe->cables[fe->n_cables];
  c->n1 = n1, c->n2 = n2, c->E_eq = e_eq, c->A = A, c->mass = mass, c->tension = sigma * A;
  invalidate(fe);
  return (long)fe->n_cables++;
}

int btw_fe_rigid(btw_ctx *ctx, btw_fe *fe, long master, long slave) {
  int rc;
  if ((rc = check_node(ctx, fe, master)) || (rc = check_node(ctx, fe, slave))) return rc;
  if (master == slave) return btw_fail(ctx, BTW_EINVAL, "rigid link %ld-%ld: same node", master, slave);
  if (fe->master[master] >= 0 || fe->master[slave] >= 0)
    return btw_fail(ctx, BTW_EINVAL,
                    "rigid link %ld-%ld: a node is already the slave of another link (no chains)",
                    master, slave);
  for (size_t j = 0; j < fe->n_nodes; j++)
    if (fe->master[j] == slave)
      return btw_fail(ctx, BTW_EINVAL, "rigid link %ld-%ld: node %ld is a master already", master,
                      slave, slave);
  if (fe->fixed[slave])
    return btw_fail(ctx, BTW_EINVAL, "rigid link %ld-%ld: the slave node is supported", master,
                    slave);
  fe->master[slave] = master;
  invalidate(fe);
  return 0;
}

int btw_fe_spring(btw_ctx *ctx, btw_fe *fe, long n1, long n2, const double k[6]) {
  int rc;
  if ((rc = check_node(ctx, fe, n1)) || (n2 >= 0 && (rc = check_node(ctx, fe, n2)))) return rc;
  for (int d = 0; d < 6; d++)
    if (!(k[d] >= 0) || !isfinite(k[d]))
      return btw_fail(ctx, BTW_EINVAL, "spring at node %ld: stiffness %g: expected a finite number >= 0",
                      n1, k[d]);
  GROW(ctx, fe->springs, fe->n_springs, fe->cap_springs);
  fe_spring *s = &fe->springs[fe->n_springs++];
  s->n1 = n1, s->n2 = n2 < 0 ? -1 : n2;
  memcpy(s->k, k, sizeof s->k);
  invalidate(fe);
  return 0;
}

int btw_fe_fix(btw_ctx *ctx, btw_fe *fe, long node, unsigned mask) {
  int rc;
  if ((rc = check_node(ctx, fe, node))) return rc;
  if (fe->master[node] >= 0 && mask)
    return btw_fail(ctx, BTW_EINVAL, "node %ld is the slave of a rigid link: support its master",
                    node);
  fe->fixed[node] |= mask & BTW_ALL_DOF;
  invalidate(fe);
  return 0;
}

int btw_fe_point_mass(btw_ctx *ctx, btw_fe *fe, long node, double m, double ixx, double iyy,
                      double izz) {
  int rc;
  if ((rc = check_node(ctx, fe, node))) return rc;
  if (!(m >= 0) || !(ixx >= 0) || !(iyy >= 0) || !(izz >= 0))
    return btw_fail(ctx, BTW_EINVAL, "point mass at node %ld: values must be >= 0", node);
  double *p = fe->pmass + 4 * node;
  p[0] += m, p[1] += ixx, p[2] += iyy, p[3] += izz;
  invalidate(fe);
  return 0;
}

int btw_fe_set_deck(btw_ctx *ctx, btw_fe *fe, const long *nodes, size_t n, double x0,
                    double radius_m) {
  if (n < 2) return btw_fail(ctx, BTW_EINVAL, "the deck line needs at least 2 nodes");
  for (size_t i = 0; i < n; i++) {
    int rc = check_node(ctx, fe, nodes[i]);
    if (rc) return rc;
    if (i && !(fe->xyz[3 * nodes[i]] > fe->xyz[3 * nodes[i - 1]]))
      return btw_fail(ctx, BTW_EINVAL, "deck node %ld: x must increase along the deck", nodes[i]);
  }
  long *d = btw_malloc(ctx, n * sizeof *d);
  if (!d) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  memcpy(d, nodes, n * sizeof *d);
  btw_free(fe->deck);
  fe->deck = d;
  fe->n_deck = n;
  fe->deck_x0 = x0;
  fe->deck_radius = radius_m > 0 ? radius_m : 1.0;
  return 0;
}

size_t btw_fe_n_nodes(const btw_fe *fe) { return fe->n_nodes; }

int btw_fe_number_(btw_ctx *ctx, btw_fe *fe) {
  (void)ctx;
  if (fe->numbered) return 0;
  btw_free(fe->eq);
  fe->eq = btw_malloc(ctx, 6 * (fe->n_nodes ? fe->n_nodes : 1) * sizeof *fe->eq);
  if (!fe->eq) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  size_t n = 0;
  for (size_t j = 0; j < fe->n_nodes; j++)
    for (int d = 0; d < 6; d++)
      fe->eq[6 * j + d] = (fe->master[j] >= 0 || (fe->fixed[j] >> d) & 1u) ? -1 : (long)n++;
  fe->n_eq = n;
  fe->numbered = 1;
  return 0;
}

size_t btw_fe_n_equations(btw_fe *fe) {
  btw_ctx c;
  btw_ctx_init(&c);
  return btw_fe_number_(&c, fe) ? 0 : fe->n_eq;
}

void btw_fe_dofmap_(const btw_fe *fe, long node, int d, fe_dofmap *out) {
  out->n = 0;
  long m = fe->master[node];
  if (m < 0) {
    long e = fe->eq[6 * node + d];
    if (e >= 0) out->eq[0] = e, out->c[0] = 1, out->n = 1;
    return;
  }
  /* u_s = u_m + θ_m × r, r = x_s − x_m; θ_s = θ_m. */
  const double *ps = fe->xyz + 3 * node, *pm = fe->xyz + 3 * m;
  double r[3] = {ps[0] - pm[0], ps[1] - pm[1], ps[2] - pm[2]};
  long terms_d[3];
  double terms_c[3];
  int nt = 0;
  terms_d[nt] = d, terms_c[nt++] = 1;
  if (d == 0) terms_d[nt] = 4, terms_c[nt++] = r[2], terms_d[nt] = 5, terms_c[nt++] = -r[1];
  if (d == 1) terms_d[nt] = 5, terms_c[nt++] = r[0], terms_d[nt] = 3, terms_c[nt++] = -r[2];
  if (d == 2) terms_d[nt] = 3, terms_c[nt++] = r[1], terms_d[nt] = 4, terms_c[nt++] = -r[0];
  for (int t = 0; t < nt; t++) {
    long e = fe->eq[6 * m + terms_d[t]];
    if (e >= 0 && terms_c[t] != 0) out->eq[out->n] = e, out->c[out->n++] = terms_c[t];
  }
}

/* ---- element matrices (global 12×12, row-major) --------------------------- */
static void beam_axes(const btw_fe *fe, const fe_beam *b, double R[3][3], double *L) {
  const double *p = fe->xyz + 3 * b->n1, *q = fe->xyz + 3 * b->n2;
  *L = dist(fe, b->n1, b->n2);
  double e1[3] = {(q[0] - p[0]) / *L, (q[1] - p[1]) / *L, (q[2] - p[2]) / *L};
  const double *u = b->up;
  double e2[3] = {u[1] * e1[2] - u[2] * e1[1], u[2] * e1[0] - u[0] * e1[2],
                  u[0] * e1[1] - u[1] * e1[0]};
  double n2 = sqrt(e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]);
  for (int i = 0; i < 3; i++) e2[i] /= n2;
  double e3[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                  e1[0] * e2[1] - e1[1] * e2[0]};
  for (int i = 0; i < 3; i++) R[0][i] = e1[i], R[1][i] = e2[i], R[2][i] = e3[i];
}

static void sym_set(double k[12][12], int i, int j, double v) { k[i][j] = k[j][i] = v; }

static void beam_local(const fe_beam *b, double L, int lumped, double k[12][12], double m[12][12]) {
  const btw_section *s = &b->s;
  memset(k, 0, 144 * sizeof(double));
  memset(m, 0, 144 * sizeof(double));
  double ea = s->E * s->A / L, gj = s->G * s->J / L;
  sym_set(k, 0, 0, ea), sym_set(k, 6, 6, ea), sym_set(k, 0, 6, -ea);
  sym_set(k, 3, 3, gj), sym_set(k, 9, 9, gj), sym_set(k, 3, 9, -gj);
  /* bending in local x–y (about z, Iz): uy = 1, 7; rz = 5, 11 */
  double py = s->Ay > 0 ? 12 * s->E * s->Iz / (s->G * s->Ay * L * L) : 0;
  double ky = s->E * s->Iz / ((1 + py) * L * L * L);
  sym_set(k, 1, 1, 12 * ky), sym_set(k, 7, 7, 12 * ky), sym_set(k, 1, 7, -12 * ky);
  sym_set(k, 1, 5, 6 * L * ky), sym_set(k, 1, 11, 6 * L * ky);
  sym_set(k, 5, 7, -6 * L * ky), sym_set(k, 7, 11, -6 * L * ky);
  sym_set(k, 5, 5, (4 + py) * L * L * ky), sym_set(k, 11, 11, (4 + py) * L * L * ky);
  sym_set(k, 5, 11, (2 - py) * L * L * ky);
  /* bending in local x–z (about y, Iy): uz = 2, 8; ry = 4, 10 (signs flip) */
  double pz = s->Az > 0 ? 12 * s->E * s->Iy / (s->G * s->Az * L * L) : 0;
  double kz = s->E * s->Iy / ((1 + pz) * L * L * L);
  sym_set(k, 2, 2, 12 * kz), sym_set(k, 8, 8, 12 * kz), sym_set(k, 2, 8, -12 * kz);
  sym_set(k, 2, 4, -6 * L * kz), sym_set(k, 2, 10, -6 * L * kz);
  sym_set(k, 4, 8, 6 * L * kz), sym_set(k, 8, 10, 6 * L * kz);
  sym_set(k, 4, 4, (4 + pz) * L * L * kz), sym_set(k, 10, 10, (4 + pz) * L * L * kz);
  sym_set(k, 4, 10, (2 - pz) * L * L * kz);

  double mt = s->mass * L, it = s->mass_inertia * L;
  if (lumped) {
    int tr[6] = {0, 1, 2, 6, 7, 8}, rot[4] = {4, 5, 10, 11};
    for (int i = 0; i < 6; i++) m[tr[i]][tr[i]] = mt / 2;
    m[3][3] = m[9][9] = it / 2;
    for (int i = 0; i < 4; i++) m[rot[i]][rot[i]] = mt * L * L / 78;
    return;
  }
  sym_set(m, 0, 0, mt / 3), sym_set(m, 6, 6, mt / 3), sym_set(m, 0, 6, mt / 6);
  sym_set(m, 3, 3, it / 3), sym_set(m, 9, 9, it / 3), sym_set(m, 3, 9, it / 6);
  double c = mt / 420;
  int yd[4] = {1, 5, 7, 11}, zd[4] = {2, 4, 8, 10};
  double my[4][4] = {{156, 22 * L, 54, -13 * L},
                     {22 * L, 4 * L * L, 13 * L, -3 * L * L},
                     {54, 13 * L, 156, -22 * L},
                     {-13 * L, -3 * L * L, -22 * L, 4 * L * L}};
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      m[yd[i]][yd[j]] = c * my[i][j];
      /* x–z plane: the rotation ry = −dw/dx flips the coupling signs */
      double sg = ((i == 1 || i == 3) != (j == 1 || j == 3)) ? -1 : 1;
      m[zd[i]][zd[j]] = c * sg * my[i][j];
    }
}

/* G = Tᵀ A T with T = blockdiag(R, R, R, R). */
static void rotate12(double R[3][3], double a[12][12], double g[12][12]) {
  double t[12][12];
  for (int i = 0; i < 12; i++)
    for (int bj = 0; bj < 4; bj++)
      for (int c = 0; c < 3; c++) {
        double s = 0;
        for (int q = 0; q < 3; q++) s += a[i][3 * bj + q] * R[q][c];
        t[i][3 * bj + c] = s;
      }
  for (int bi = 0; bi < 4; bi++)
    for (int r = 0; r < 3; r++)
      for (int j = 0; j < 12; j++) {
        double s = 0;
        for (int q = 0; q < 3; q++) s += R[q][r] * t[3 * bi + q][j];
        g[3 * bi + r][j] = s;
      }
}

/* ---- assembly -------------------------------------------------------------- */
typedef struct trip {
  int r, c;
  double k, m;
} trip;

typedef struct tlist {
  trip *t;
  size_t n, cap;
} tlist;

static int push(btw_ctx *ctx, tlist *l, long r, long c, double k, double m) {
  if (r > c) {
    long s = r;
    r = c, c = s;
  }
  GROW(ctx, l->t, l->n, l->cap);
  l->t[l->n++] = (trip){(int)r, (int)c, k, m};
  return 0;
}

/* Scatter an element matrix over the DOFs (node, d) of `nodes`. */
static int scatter(btw_ctx *ctx, const btw_fe *fe, tlist *l, const long *nodes, int nn,
                   const double *k, const double *m) {
  int nd = 6 * nn;
  fe_dofmap map[18];
  for (int a = 0; a < nn; a++)
    for (int d = 0; d < 6; d++) btw_fe_dofmap_(fe, nodes[a], d, &map[6 * a + d]);
  for (int i = 0; i < nd; i++)
    for (int j = i; j < nd; j++) {
      double kv = k ? k[i * nd + j] : 0, mv = m ? m[i * nd + j] : 0;
      if (kv == 0 && mv == 0) continue;
      for (int p = 0; p < map[i].n; p++)
        for (int q = (i == j ? p : 0); q < map[j].n; q++) {
          /* Quadratic form: an off-diagonal element pair (i,j) adds K_ij to the
           * upper entry (r,s) once, or 2·K_ij when r == s; a diagonal K_ii
           * adds c_p c_q K_ii once per unordered pair (p, q). */
          double c = map[i].c[p] * map[j].c[q];
          long r = map[i].eq[p], s = map[j].eq[q];
          double f = (i != j && r == s) ? 2 : 1;
          int rc = push(ctx, l, r, s, f * c * kv, f * c * mv);
          if (rc) return rc;
        }
    }
  return 0;
}

static int cmp_trip(const void *a, const void *b) {
  const trip *x = a, *y = b;
  if (x->c != y->c) return x->c < y->c ? -1 : 1;
  return (x->r > y->r) - (x->r < y->r);
}

int btw_fe_assemble_(btw_ctx *ctx, btw_fe *fe) {
  int rc = btw_fe_number_(ctx, fe);
  if (rc) return rc;
  if (fe->kv) return 0;
  if (fe->n_eq == 0) return btw_fail(ctx, BTW_EINVAL, "the model has no free degree of freedom");
  tlist l = {0};
  int lumped = fe->mass_kind == BTW_MASS_LUMPED;
  for (size_t e = 0; e < fe->n_beams && !rc; e++) {
    const fe_beam *b = &fe->beams[e];
    double R[3][3], L, kl[12][12], ml[12][12], kg[12][12], mg[12][12];
    beam_axes(fe, b, R, &L);
    beam_local(b, L, lumped, kl, ml);
    rotate12(R, kl, kg);
    rotate12(R, ml, mg);
    long nodes[2] = {b->n1, b->n2};
    rc = scatter(ctx, fe, &l, nodes, 2, &kg[0][0], &mg[0][0]);
  }
  for (size_t e = 0; e < fe->n_cables && !rc; e++) {
    const fe_cable *c = &fe->cables[e];
    const double *p = fe->xyz + 3 * c->n1, *q = fe->xyz + 3 * c->n2;
    double L = dist(fe, c->n1, c->n2), n[3] = {(q[0] - p[0]) / L, (q[1] - p[1]) / L, (q[2] - p[2]) / L};
    double k[12][12] = {{0}}, m[12][12] = {{0}}, ea = c->E_eq * c->A / L, tg = c->tension / L;
    /* elastic E_eq·A/L·n nᵀ plus the geometric (stress) stiffness of the
     * dead-load tension, T/L·(I − n nᵀ) (a taut string's lateral stiffness) */
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double v = ea * n[i] * n[j] + tg * ((i == j) - n[i] * n[j]);
        k[i][j] = k[6 + i][6 + j] = v;
        k[i][6 + j] = k[6 + i][j] = -v;
      }
    for (int i = 0; i < 3; i++) m[i][i] = m[6 + i][6 + i] = c->mass * L / 2;
    long nodes[2] = {c->n1, c->n2};
    rc = scatter(ctx, fe, &l, nodes, 2, &k[0][0], &m[0][0]);
  }
  for (size_t e = 0; e < fe->n_springs && !rc; e++) {
    const fe_spring *s = &fe->springs[e];
    if (s->n2 < 0) {
      double k[6][6] = {{0}};
      for (int d = 0; d < 6; d++) k[d][d] = s->k[d];
      rc = scatter(ctx, fe, &l, &s->n1, 1, &k[0][0], NULL);
    } else {
      double k[12][12] = {{0}};
      for (int d = 0; d < 6; d++) {
        k[d][d] = k[6 + d][6 + d] = s->k[d];
        k[d][6 + d] = k[6 + d][d] = -s->k[d];
      }
      long nodes[2] = {s->n1, s->n2};
      rc = scatter(ctx, fe, &l, nodes, 2, &k[0][0], NULL);
    }
  }
  for (size_t j = 0; j < fe->n_nodes && !rc; j++) {
    const double *pm = fe->pmass + 4 * j;
    if (pm[0] == 0 && pm[1] == 0 && pm[2] == 0 && pm[3] == 0) continue;
    double m[6][6] = {{0}};
    m[0][0] = m[1][1] = m[2][2] = pm[0];
    m[3][3] = pm[1], m[4][4] = pm[2], m[5][5] = pm[3];
    long node = (long)j;
    rc = scatter(ctx, fe, &l, &node, 1, NULL, &m[0][0]);
  }
  if (rc) {
    btw_free(l.t);
    return rc;
  }
  /* every equation gets a diagonal entry, so the pattern is complete */
  for (size_t i = 0; i < fe->n_eq && !rc; i++) rc = push(ctx, &l, (long)i, (long)i, 0, 0);
  if (rc) {
    btw_free(l.t);
    return rc;
  }
  qsort(l.t, l.n, sizeof *l.t, cmp_trip);
  size_t nnz = 0;
  for (size_t i = 0; i < l.n; i++)
    if (i == 0 || l.t[i].r != l.t[i - 1].r || l.t[i].c != l.t[i - 1].c) nnz++;
  fe->cp = btw_calloc(ctx, fe->n_eq + 1, sizeof *fe->cp);
  fe->ri = btw_malloc(ctx, nnz * sizeof *fe->ri);
  fe->kv = btw_calloc(ctx, nnz, sizeof *fe->kv);
  fe->mv = btw_calloc(ctx, nnz, sizeof *fe->mv);
  if (!fe->cp || !fe->ri || !fe->kv || !fe->mv) {
    btw_free(l.t);
    invalidate(fe);
    fe->numbered = 0;
    return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  }
  long q = -1;
  for (size_t i = 0; i < l.n; i++) {
    if (i == 0 || l.t[i].r != l.t[i - 1].r || l.t[i].c != l.t[i - 1].c) {
      q++;
      fe->ri[q] = l.t[i].r;
      fe->cp[l.t[i].c + 1]++;
    }
    fe->kv[q] += l.t[i].k;
    fe->mv[q] += l.t[i].m;
  }
  for (size_t c = 0; c < fe->n_eq; c++) fe->cp[c + 1] += fe->cp[c];
  fe->nnz = nnz;
  btw_free(l.t);
  /* A free DOF without stiffness makes K singular: name it. */
  for (size_t c = 0; c < fe->n_eq; c++) {
    double d = fe->kv[fe->cp[c + 1] - 1]; /* the diagonal is the last entry */
    if (!(d > 0)) {
      static const char *dn[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};
      for (size_t j = 0; j < fe->n_nodes; j++)
        for (int dd = 0; dd < 6; dd++)
          if (fe->eq[6 * j + dd] == (long)c) {
            const double *p = fe->xyz + 3 * j;
            rc = btw_fail(ctx, BTW_EINVAL,
                          "node %zu (%g, %g, %g) DOF %s has no stiffness: support it or connect "
                          "it to an element",
                          j, p[0], p[1], p[2], dn[dd]);
          }
      invalidate(fe);
      return rc ? rc : btw_fail(ctx, BTW_EINTERNAL, "zero stiffness");
    }
  }
  return 0;
}
