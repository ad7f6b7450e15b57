/* kinematics.c — vehicle kinematics for the dynamics: test crossings given
 * in closed form, and the traffic's frames smoothed (solver.h explains the
 * kernel and what it costs).
 *
 * Each vehicle keeps the frames of the last few seconds: (t_j, s_j, e_j)
 * with s unwrapped on a ring.  Between frames the traffic's path is linear
 * in s (SUMO's Euler update) and its lateral position is the lane reported
 * at the end of the interval (the rule changes lanes at the start of a
 * step); before its first and after its last frame a vehicle is carried on
 * at the speed of its first and last interval.  Each smoothed quantity is
 * ∫ K(u) f(t+u) du with K the quadratic B-spline of three boxes of width W
 * (support ±1.5 W, piecewise quadratic): the integrand is a polynomial of
 * degree ≤ 3 between the kernel's knots and the frame times, so two-point
 * Gauss–Legendre on every such piece is exact.
 *
 * Invariants: frames come in increasing time; a vehicle's buffer holds its
 * frames in order, the newest last; memory grows only while the busiest
 * moment so far is exceeded (buffers and the id table grow geometrically).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver.h"

typedef struct kin_frame {
  double t, s, e;
  int lane;
} kin_frame;

/* The smoothed path between two breakpoints (times where a kernel knot
 * meets a frame time): one polynomial of degree <= 4 in τ = (t − t0)/h for
 * s − s0 and for e, found from five values and then evaluated for every
 * substep of the piece (with 1 s frames and the default windows a piece is
 * one second: 5 kernel integrals instead of 200). */
typedef struct kin_piece {
  double t0, t1, h, s0;
  double cs[5], ce[5];
} kin_piece;

typedef struct kin_vehicle {
  kin_frame *f; /* ring buffer */
  int cap, head, count; /* oldest at head */
  double s_wrapped;     /* last frame's s as given (for unwrapping) */
  double first_t, last_t;
  int alive;            /* present in the last frame */
  int have_piece;
  kin_piece pc;
} kin_vehicle;

struct btw_kin {
  btw_kin_params p;
  double span_s;       /* 1.5 * max window: how far ahead the kernel reaches */
  kin_vehicle **veh;   /* by id */
  size_t n_ids;
  int *known;          /* ids with a record, in order of arrival */
  size_t n_known, cap_known;
  double t_last;
  int have_frame;
  unsigned char *seen; /* scratch for push, by id */
  double max_lead, max_accel;
  double v_seen;       /* largest frame-to-frame speed so far (for the window's margin) */
  double vinv[5][5];   /* inverse Vandermonde matrix of the nodes 0, 1/4, .., 1 */
};

static const double GAUSS = 0.57735026918962576451; /* 1/sqrt(3) */

int btw_kin_create(btw_ctx *ctx, const btw_kin_params *p, btw_kin **out) {
  *out = NULL;
  if (!(p->window_s > 0 && p->window_s <= 60) || !(p->lateral_window_s > 0 && p->lateral_window_s <= 60))
    return btw_fail(ctx, BTW_EINVAL, "kinematics: windows %g s and %g s: expected (0, 60] s", p->window_s,
                    p->lateral_window_s);
  if (!(p->road_length_m >= 0) || !isfinite(p->road_length_m))
    return btw_fail(ctx, BTW_EINVAL, "kinematics: road length %g m: expected >= 0", p->road_length_m);
  btw_kin *k = btw_calloc(ctx, 1, sizeof *k);
  if (!k) return BTW_ENOMEM;
  k->p = *p;
  k->span_s = 1.5 * fmax(p->window_s, p->lateral_window_s);
  /* V[i][j] = τ_i^j, τ_i = i/4: invert by Gauss–Jordan (exact enough: 5x5,
   * condition ~ 700) */
  double A[5][10];
  for (int i = 0; i < 5; i++)
    for (int j = 0; j < 5; j++) A[i][j] = pow(i / 4.0, j), A[i][5 + j] = i == j;
  for (int c = 0; c < 5; c++) {
    int piv = c;
    for (int r = c + 1; r < 5; r++)
      if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
    for (int j = 0; j < 10; j++) {
      double t = A[c][j];
      A[c][j] = A[piv][j], A[piv][j] = t;
    }
    double d = A[c][c];
    for (int j = 0; j < 10; j++) A[c][j] /= d;
    for (int r = 0; r < 5; r++)
      if (r != c) {
        double f = A[r][c];
        for (int j = 0; j < 10; j++) A[r][j] -= f * A[c][j];
      }
  }
  for (int i = 0; i < 5; i++)
    for (int j = 0; j < 5; j++) k->vinv[i][j] = A[i][5 + j];
  *out = k;
  return 0;
}

void btw_kin_destroy(btw_kin *k) {
  if (!k) return;
  for (size_t i = 0; i < k->n_ids; i++)
    if (k->veh[i]) btw_free(k->veh[i]->f), btw_free(k->veh[i]);
  btw_free(k->veh);
  btw_free(k->known);
  btw_free(k->seen);
  btw_free(k);
}

static int grow_ids(btw_ctx *ctx, btw_kin *k, size_t need) {
  if (need <= k->n_ids) return 0;
  size_t cap = k->n_ids ? k->n_ids : 64;
  while (cap < need) cap *= 2;
  kin_vehicle **v = btw_realloc(ctx, k->veh, cap * sizeof *v);
  if (!v) return btw_fail(ctx, BTW_ENOMEM, "kinematics: out of memory for %zu vehicles", cap);
  k->veh = v;
  unsigned char *s = btw_realloc(ctx, k->seen, cap);
  if (!s) return btw_fail(ctx, BTW_ENOMEM, "kinematics: out of memory for %zu vehicles", cap);
  k->seen = s;
  memset(k->veh + k->n_ids, 0, (cap - k->n_ids) * sizeof *v);
  memset(k->seen + k->n_ids, 0, cap - k->n_ids);
  k->n_ids = cap;
  return 0;
}

static kin_frame *frame_at(const kin_vehicle *v, int j) { return &v->f[(v->head + j) % v->cap]; }

static int append(btw_ctx *ctx, kin_vehicle *v, const kin_frame *fr) {
  if (v->count == v->cap) {
    int cap = v->cap ? 2 * v->cap : 32;
    kin_frame *f = btw_malloc(ctx, (size_t)cap * sizeof *f);
    if (!f) return btw_fail(ctx, BTW_ENOMEM, "kinematics: out of memory");
    for (int j = 0; j < v->count; j++) f[j] = *frame_at(v, j);
    btw_free(v->f);
    v->f = f, v->cap = cap, v->head = 0;
  }
  v->f[(v->head + v->count) % v->cap] = *fr;
  v->count++;
  return 0;
}

int btw_kin_push(btw_ctx *ctx, btw_kin *k, double t, size_t n, const int *id, const double *s,
                 const int *lane, const double *e) {
  if (!isfinite(t) || (k->have_frame && !(t > k->t_last)))
    return btw_fail(ctx, BTW_EINVAL, "kinematics: frame at t = %g s after one at %g s: times must increase", t,
                    k->t_last);
  const double L = k->p.road_length_m;
  int rc;
  for (size_t i = 0; i < n; i++) {
    if (id[i] < 0) return btw_fail(ctx, BTW_EINVAL, "kinematics: vehicle id %d: expected >= 0", id[i]);
    if (!isfinite(s[i]) || !isfinite(e[i]))
      return btw_fail(ctx, BTW_EINVAL, "kinematics: vehicle %d at t = %g s: position not finite", id[i], t);
    if ((rc = grow_ids(ctx, k, (size_t)id[i] + 1))) return rc;
    kin_vehicle *v = k->veh[id[i]];
    if (v && !v->alive) { /* an id seen before, gone, and back: a new vehicle */
      v->count = 0, v->head = 0, v->have_piece = 0;
    }
    if (!v) {
      if (!(v = btw_calloc(ctx, 1, sizeof *v))) return btw_fail(ctx, BTW_ENOMEM, "kinematics: out of memory");
      k->veh[id[i]] = v;
      if (k->n_known == k->cap_known) {
        size_t cap = k->cap_known ? 2 * k->cap_known : 64;
        int *g = btw_realloc(ctx, k->known, cap * sizeof *g);
        if (!g) return btw_fail(ctx, BTW_ENOMEM, "kinematics: out of memory");
        k->known = g, k->cap_known = cap;
      }
      k->known[k->n_known++] = id[i];
    }
    kin_frame fr = {t, s[i], e[i], lane[i]};
    if (v->count > 0) {
      double d = s[i] - v->s_wrapped;
      if (L > 0) d -= L * round(d / L);
      const kin_frame *last = frame_at(v, v->count - 1);
      fr.s = last->s + d;
      if (t > last->t) k->v_seen = fmax(k->v_seen, fabs(d) / (t - last->t));
    } else {
      v->first_t = t;
    }
    v->s_wrapped = s[i];
    v->last_t = t;
    v->alive = 1;
    if ((rc = append(ctx, v, &fr))) return rc;
    k->seen[id[i]] = 1;
  }
  /* the ones not in this frame have left; drop frames no evaluation needs
   * (btw_kin_at accepts t >= t_last − 2·span − 2: see valid_from) */
  const double keep_from = t - 3 * k->span_s - 4.0;
  for (size_t j = 0; j < k->n_known; j++) {
    kin_vehicle *v = k->veh[k->known[j]];
    if (!k->seen[k->known[j]]) v->alive = 0;
    k->seen[k->known[j]] = 0;
    while (v->count > 2 && frame_at(v, 1)->t < keep_from) {
      v->head = (v->head + 1) % v->cap;
      v->count--;
    }
  }
  /* forget vehicles long gone (their slots of the id table stay) */
  size_t w = 0;
  for (size_t j = 0; j < k->n_known; j++) {
    kin_vehicle *v = k->veh[k->known[j]];
    if (!v->alive && v->last_t < keep_from) {
      btw_free(v->f), btw_free(v);
      k->veh[k->known[j]] = NULL;
      continue;
    }
    k->known[w++] = k->known[j];
  }
  k->n_known = w;
  k->t_last = t;
  k->have_frame = 1;
  return 0;
}

double btw_kin_ready_until(const btw_kin *k) { return k->have_frame ? k->t_last - k->span_s : -INFINITY; }

/* ---- the kernel: quadratic B-spline of three boxes of width W ----------- */
/* K, K', K'' at u (support [-1.5W, 1.5W]). */
static void kernel(double u, double W, double *K, double *K1, double *K2) {
  double x = u / W + 1.5;
  if (x <= 0 || x >= 3) {
    *K = *K1 = *K2 = 0;
    return;
  }
  double b, b1, b2;
  if (x < 1) {
    b = 0.5 * x * x, b1 = x, b2 = 1;
  } else if (x < 2) {
    b = 0.5 * (-2 * x * x + 6 * x - 3), b1 = -2 * x + 3, b2 = -2;
  } else {
    double y = 3 - x;
    b = 0.5 * y * y, b1 = -y, b2 = 1;
  }
  *K = b / W, *K1 = b1 / (W * W), *K2 = b2 / (W * W * W);
}

/* The frame interval index holding sigma: j with t_j <= sigma < t_{j+1};
 * -1 before the first, count-1 after the last. */
static int interval_of(const kin_vehicle *v, double sigma, int hint) {
  int j = hint < 0 ? 0 : hint;
  if (j > v->count - 1) j = v->count - 1;
  while (j > 0 && frame_at(v, j)->t > sigma) j--;
  if (frame_at(v, 0)->t > sigma) return -1;
  while (j + 1 < v->count && frame_at(v, j + 1)->t <= sigma) j++;
  return j;
}

/* The traffic's path at sigma: position, speed (slope of the interval) and
 * lateral position (of the interval's end). */
static void raw(const kin_vehicle *v, double sigma, int j, double *s, double *vel, double *e) {
  int m = v->count;
  if (m == 1) {
    const kin_frame *f = frame_at(v, 0);
    *s = f->s, *vel = 0, *e = f->e;
    return;
  }
  int a = j < 0 ? 0 : j >= m - 1 ? m - 2 : j;
  const kin_frame *f0 = frame_at(v, a), *f1 = frame_at(v, a + 1);
  double slope = (f1->s - f0->s) / (f1->t - f0->t);
  *vel = slope;
  *s = f0->s + slope * (sigma - f0->t);
  *e = j < 0 ? f0->e : j >= m - 1 ? f1->e : f1->e;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Longitudinal (window W) and lateral (window Wl) smoothing at t. */
static void smooth(const kin_vehicle *v, double t, double W, double Wl, btw_solver_kin *out) {
  double span = 1.5 * fmax(W, Wl);
  double bp[256];
  int nb = 0;
  double knots[8] = {-1.5 * W, -0.5 * W, 0.5 * W, 1.5 * W, -1.5 * Wl, -0.5 * Wl, 0.5 * Wl, 1.5 * Wl};
  for (int i = 0; i < 8; i++) bp[nb++] = t + knots[i];
  for (int j = 0; j < v->count && nb < 256; j++) {
    double tj = frame_at(v, j)->t;
    if (tj > t - span && tj < t + span) bp[nb++] = tj;
  }
  qsort(bp, (size_t)nb, sizeof *bp, cmp_double);
  double s = 0, vel = 0, a = 0, e = 0, ed = 0, edd = 0;
  int hint = 0;
  for (int i = 0; i + 1 < nb; i++) {
    double lo = bp[i], hi = bp[i + 1];
    if (!(hi > lo)) continue;
    double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    int j = interval_of(v, mid, hint); /* the same frame interval over the whole piece */
    hint = j < 0 ? 0 : j;
    for (int g = -1; g <= 1; g += 2) {
      double sig = mid + g * GAUSS * half, u = sig - t;
      double rs, rv, re, K, K1, K2, L, L1, L2;
      raw(v, sig, j, &rs, &rv, &re);
      kernel(u, W, &K, &K1, &K2);
      kernel(u, Wl, &L, &L1, &L2);
      s += half * K * rs;
      vel += half * K * rv;
      a -= half * K1 * rv;
      e += half * L * re;
      ed -= half * L1 * re;
      edd += half * L2 * re;
    }
  }
  *out = (btw_solver_kin){.s = s, .v = vel, .a = a, .e = e, .ed = ed, .edd = edd};
}

/* The breakpoints around t: the latest <= t and the earliest > t, among
 * the times frame − knot (both kernels), the second capped at `limit`. */
static void breakpoints(const btw_kin *k, const kin_vehicle *v, double t, double limit, double *lo, double *hi) {
  const double W = k->p.window_s, Wl = k->p.lateral_window_s;
  const double knots[8] = {-1.5 * W, -0.5 * W, 0.5 * W, 1.5 * W, -1.5 * Wl, -0.5 * Wl, 0.5 * Wl, 1.5 * Wl};
  double a = -INFINITY, b = limit;
  for (int j = 0; j < v->count; j++) {
    double tj = frame_at(v, j)->t;
    for (int q = 0; q < 8; q++) {
      double bp = tj - knots[q];
      if (bp <= t) a = fmax(a, bp);
      else b = fmin(b, bp);
    }
  }
  if (!isfinite(a)) a = t;
  *lo = a, *hi = b;
}

static void fit_piece(const btw_kin *k, kin_vehicle *v, double t0, double t1) {
  kin_piece *pc = &v->pc;
  double ys[5], ye[5];
  pc->t0 = t0, pc->t1 = t1, pc->h = t1 - t0;
  for (int i = 0; i < 5; i++) {
    btw_solver_kin q;
    smooth(v, t0 + pc->h * i / 4.0, k->p.window_s, k->p.lateral_window_s, &q);
    if (i == 0) pc->s0 = q.s;
    ys[i] = q.s - pc->s0, ye[i] = q.e;
  }
  for (int a = 0; a < 5; a++) {
    double cs = 0, ce = 0;
    for (int i = 0; i < 5; i++) cs += k->vinv[a][i] * ys[i], ce += k->vinv[a][i] * ye[i];
    pc->cs[a] = cs, pc->ce[a] = ce;
  }
  v->have_piece = 1;
}

/* Value and first two t-derivatives of the piece's polynomial c at t. */
static void poly(const kin_piece *pc, const double *c, double t, double *f, double *f1, double *f2) {
  double u = (t - pc->t0) / pc->h;
  *f = c[0] + u * (c[1] + u * (c[2] + u * (c[3] + u * c[4])));
  *f1 = (c[1] + u * (2 * c[2] + u * (3 * c[3] + u * 4 * c[4]))) / pc->h;
  *f2 = (2 * c[2] + u * (6 * c[3] + u * 12 * c[4])) / (pc->h * pc->h);
}

/* Is raw road position s inside the window (wrapped on a ring)? */
static int in_window(const btw_kin *k, double s) {
  const btw_kin_params *p = &k->p;
  if (!(p->zone_to_m > p->zone_from_m)) return 1;
  double margin = (13.0 / 64.0) * k->v_seen * p->window_s + 20.0, L = p->road_length_m;
  double lo = p->zone_from_m - margin, len = p->zone_to_m - p->zone_from_m + 2 * margin;
  if (L > 0) {
    if (len >= L) return 1;
    double d = fmod(s - lo, L);
    if (d < 0) d += L;
    return d <= len;
  }
  return s >= lo && s <= lo + len;
}

BTW_HOT int btw_kin_at(btw_kin *k, double t, btw_solver_input *in, size_t cap, size_t *n) {
  size_t m = 0;
  *n = 0;
  if (!k->have_frame || t < k->t_last - 2 * k->span_s - 2.0 || t > k->t_last + 1e-9)
    return BTW_EINVAL; /* frames it needs are forgotten or not there yet */
  const double ready = btw_kin_ready_until(k);
  for (size_t j = 0; j < k->n_known; j++) {
    kin_vehicle *v = k->veh[k->known[j]];
    if (v->count == 0 || t < v->first_t || t > v->last_t) continue;
    int jj = interval_of(v, t, v->count - 1);
    double rs, rv, re;
    raw(v, t, jj, &rs, &rv, &re);
    if (!in_window(k, rs)) {
      v->have_piece = 0;
      continue;
    }
    if (m < cap) {
      btw_solver_input *x = &in[m];
      x->id = k->known[j];
      x->model = NULL;
      const kin_frame *f = frame_at(v, jj < 0 ? 0 : jj + 1 < v->count ? jj + 1 : jj);
      x->lane = f->lane;
      if (!(v->have_piece && t >= v->pc.t0 && t <= v->pc.t1)) {
        double lo, hi;
        breakpoints(k, v, t, t <= ready ? ready : t, &lo, &hi);
        if (hi - lo > 1e-6) fit_piece(k, v, lo, hi);
        else v->have_piece = 0;
      }
      if (v->have_piece) {
        btw_solver_kin *q = &x->kin;
        poly(&v->pc, v->pc.cs, t, &q->s, &q->v, &q->a);
        q->s += v->pc.s0;
        poly(&v->pc, v->pc.ce, t, &q->e, &q->ed, &q->edd);
      } else { /* a sliver between two breakpoints: directly */
        smooth(v, t, k->p.window_s, k->p.lateral_window_s, &x->kin);
      }
      double lead = fabs(x->kin.s - rs);
      if (lead > k->max_lead) k->max_lead = lead;
      if (fabs(x->kin.a) > k->max_accel) k->max_accel = fabs(x->kin.a);
    }
    m++;
  }
  *n = m;
  return m <= cap ? 0 : BTW_EINVAL;
}

double btw_kin_max_lead_m(const btw_kin *k) { return k->max_lead; }
double btw_kin_max_accel(const btw_kin *k) { return k->max_accel; }

/* ---- prescribed ----------------------------------------------------------- */
int btw_prescribed_at(const btw_prescribed *p, double t, double lane_offset, btw_solver_kin *k) {
  if (t < p->depart_s) return 1;
  double tau = t - p->depart_s, v = p->speed + p->accel * tau, a = p->accel;
  if (p->accel < 0 && v <= 0) { /* stopped */
    tau = -p->speed / p->accel;
    v = 0, a = 0;
  }
  double s = p->front_m - p->ref_from_front + p->speed * tau + 0.5 * p->accel * tau * tau;
  *k = (btw_solver_kin){.s = s, .v = v, .a = a, .e = lane_offset, .ed = 0, .edd = 0};
  return 0;
}

/* ---- checkpoint ----------------------------------------------------------------- */
int btw_kin_save(btw_ctx *ctx, const btw_kin *k, FILE *f) {
  int rc = btw_ckpt_tag(ctx, f, "kin");
  if (!rc) rc = BTW_CKPT_PUT(ctx, f, k->t_last);
  if (!rc) rc = BTW_CKPT_PUT(ctx, f, k->have_frame);
  if (!rc) rc = BTW_CKPT_PUT(ctx, f, k->max_lead);
  if (!rc) rc = BTW_CKPT_PUT(ctx, f, k->max_accel);
  if (!rc) rc = BTW_CKPT_PUT(ctx, f, k->v_seen);
  if (!rc) rc = BTW_CKPT_PUT(ctx, f, k->n_known);
  for (size_t j = 0; j < k->n_known && !rc; j++) {
    const kin_vehicle *v = k->veh[k->known[j]];
    rc = BTW_CKPT_PUT(ctx, f, k->known[j]);
    if (!rc) rc = BTW_CKPT_PUT(ctx, f, v->count);
    for (int i = 0; i < v->count && !rc; i++) rc = btw_ckpt_put(ctx, f, frame_at(v, i), sizeof(kin_frame));
    if (!rc) rc = BTW_CKPT_PUT(ctx, f, v->s_wrapped);
    if (!rc) rc = BTW_CKPT_PUT(ctx, f, v->first_t);
    if (!rc) rc = BTW_CKPT_PUT(ctx, f, v->last_t);
    if (!rc) rc = BTW_CKPT_PUT(ctx, f, v->alive);
    if (!rc) rc = BTW_CKPT_PUT(ctx, f, v->have_piece);
    if (!rc) rc = BTW_CKPT_PUT(ctx, f, v->pc);
  }
  return rc;
}

int btw_kin_restore(btw_ctx *ctx, btw_kin *k, FILE *f) {
  size_t n = 0;
  if (k->n_known) return btw_fail(ctx, BTW_EINVAL, "checkpoint: restore into used kinematics");
  int rc = btw_ckpt_expect(ctx, f, "kin");
  if (!rc) rc = BTW_CKPT_GET(ctx, f, k->t_last);
  if (!rc) rc = BTW_CKPT_GET(ctx, f, k->have_frame);
  if (!rc) rc = BTW_CKPT_GET(ctx, f, k->max_lead);
  if (!rc) rc = BTW_CKPT_GET(ctx, f, k->max_accel);
  if (!rc) rc = BTW_CKPT_GET(ctx, f, k->v_seen);
  if (!rc) rc = BTW_CKPT_GET(ctx, f, n);
  if (!rc && n > 10000000) return btw_fail(ctx, BTW_EINVAL, "checkpoint: corrupt kinematics (%zu vehicles)", n);
  if (!rc && n) {
    int *g = btw_realloc(ctx, k->known, n * sizeof *g);
    if (!g) return btw_fail(ctx, BTW_ENOMEM, "kinematics: out of memory");
    k->known = g, k->cap_known = n;
  }
  for (size_t j = 0; j < n && !rc; j++) {
    int id = -1, count = 0;
    rc = BTW_CKPT_GET(ctx, f, id);
    if (!rc) rc = BTW_CKPT_GET(ctx, f, count);
    if (!rc && (id < 0 || count < 0 || count > 1000000 || ((size_t)id < k->n_ids && k->veh[id])))
      rc = btw_fail(ctx, BTW_EINVAL, "checkpoint: corrupt kinematics (vehicle %d, %d frames)", id, count);
    if (!rc) rc = grow_ids(ctx, k, (size_t)id + 1);
    if (rc) break;
    kin_vehicle *v = btw_calloc(ctx, 1, sizeof *v);
    if (!v) return btw_fail(ctx, BTW_ENOMEM, "kinematics: out of memory");
    k->veh[id] = v;
    k->known[k->n_known++] = id;
    for (int i = 0; i < count && !rc; i++) {
      kin_frame fr;
      rc = btw_ckpt_get(ctx, f, &fr, sizeof fr);
      if (!rc) rc = append(ctx, v, &fr);
    }
    if (!rc) rc = BTW_CKPT_GET(ctx, f, v->s_wrapped);
    if (!rc) rc = BTW_CKPT_GET(ctx, f, v->first_t);
    if (!rc) rc = BTW_CKPT_GET(ctx, f, v->last_t);
    if (!rc) rc = BTW_CKPT_GET(ctx, f, v->alive);
    if (!rc) rc = BTW_CKPT_GET(ctx, f, v->have_piece);
    if (!rc) rc = BTW_CKPT_GET(ctx, f, v->pc);
  }
  return rc;
}
