/* eigen.c — the generalised symmetric eigenproblem K φ = ω² M φ of an FE
 * model, lowest n modes, mass-normalised (φᵀ M φ = 1); deck extraction into
 * a modal bridge; export of generic node/mode tables.  Signs, and the basis
 * within a group of equal frequencies, follow a fixed rule (canonicalise)
 * so that thread counts and machines give the same modes.
 *
 * Dense: LAPACKE_dsygvx (itype 1, range 'I'), O(n³), for small models and
 * as the reference.  Sparse: shift-invert Lanczos, ARPACK dsaupd/dseupd in
 * mode 3 (OP = (K − σM)⁻¹ M, B = M; Lehoucq, Sorensen & Yang, "ARPACK Users'
 * Guide", SIAM 1998, §3.2.3) with the factorisation of K − σM by CHOLMOD
 * (Chen, Davis, Hager & Rajamanickam, ACM TOMS 35(3), 2008).  σ is a small
 * negative shift so K − σM stays positive definite for a supported model.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <arpack/arpack.h>
#include <cholmod.h>
#include <lapacke.h>

#include "bridge_impl.h"

void btw_fe_modes_destroy(btw_fe_modes *m) {
  if (!m) return;
  btw_free(m->omega2);
  btw_free(m->phi);
  btw_free(m);
}

/* y = A x for the symmetric matrix stored as its upper triangle. */
static void symv(const btw_fe *fe, const double *v, const double *x, double *y) {
  size_t n = fe->n_eq;
  memset(y, 0, n * sizeof *y);
  for (size_t c = 0; c < n; c++)
    for (int q = fe->cp[c]; q < fe->cp[c + 1]; q++) {
      size_t r = (size_t)fe->ri[q];
      y[r] += v[q] * x[c];
      if (r != c) y[c] += v[q] * x[r];
    }
}

int btw_eigen_dense_(btw_ctx *ctx, btw_fe *fe, size_t nm, btw_fe_modes *out) {
  size_t n = fe->n_eq;
  double *a = btw_calloc(ctx, n * n, sizeof *a), *b = btw_calloc(ctx, n * n, sizeof *b);
  double *w = btw_malloc(ctx, n * sizeof *w);
  lapack_int *ifail = btw_malloc(ctx, n * sizeof *ifail);
  if (!a || !b || !w || !ifail) {
    btw_free(a), btw_free(b), btw_free(w), btw_free(ifail);
    return btw_fail(ctx, BTW_ENOMEM, "dense eigensolver: out of memory for %zu equations", n);
  }
  /* Symmetric Jacobi scaling S K S, S M S with S = diag(K)^-1/2: rotations
   * and translations (and stiff springs) then have comparable scales, which
   * keeps the Cholesky-based reduction of dsygvx accurate for the low modes.
   * Eigenvalues are unchanged; φ = S φ̃. */
  double *sc = btw_malloc(ctx, n * sizeof *sc);
  if (!sc) {
    btw_free(a), btw_free(b), btw_free(w), btw_free(ifail);
    return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  }
  for (size_t c = 0; c < n; c++) sc[c] = 1 / sqrt(fe->kv[fe->cp[c + 1] - 1]);
  for (size_t c = 0; c < n; c++)
    for (int q = fe->cp[c]; q < fe->cp[c + 1]; q++) {
      size_t r = (size_t)fe->ri[q];
      a[c * n + r] = fe->kv[q] * sc[r] * sc[c]; /* column-major, upper (r <= c) */
      b[c * n + r] = fe->mv[q] * sc[r] * sc[c];
    }
  lapack_int found = 0;
  lapack_int info = LAPACKE_dsygvx(LAPACK_COL_MAJOR, 1, 'V', 'I', 'U', (lapack_int)n, a,
                                   (lapack_int)n, b, (lapack_int)n, 0, 0, 1, (lapack_int)nm,
                                   2 * LAPACKE_dlamch('S'), &found, w, out->phi, (lapack_int)n,
                                   ifail);
  btw_free(a), btw_free(b), btw_free(ifail);
  for (size_t k = 0; k < (size_t)found && k < nm; k++)
    for (size_t i = 0; i < n; i++) out->phi[k * n + i] *= sc[i];
  btw_free(sc);
  if (info != 0 || (size_t)found != nm) {
    btw_free(w);
    if (info > (lapack_int)n)
      return btw_fail(ctx, BTW_ENUMERIC,
                      "dense eigensolver: the mass matrix is not positive definite (a DOF without "
                      "mass? use consistent mass or add rotational inertia)");
    return btw_fail(ctx, BTW_ENUMERIC, "dense eigensolver (dsygvx) failed: info = %d",
                    (int)info);
  }
  memcpy(out->omega2, w, nm * sizeof *w);
  btw_free(w);
  return 0;
}

int btw_eigen_sparse_(btw_ctx *ctx, btw_fe *fe, size_t nm, btw_fe_modes *out) {
  size_t n = fe->n_eq;
  if (nm >= n) return btw_fail(ctx, BTW_EINVAL, "sparse eigensolver: %zu modes of %zu equations: "
                                                "use the dense solver", nm, n);
  /* Shift: a small fraction below the smallest ω² guess keeps K − σM
   * positive definite; its value only moves the Lanczos convergence. */
  double sigma = -1e-6;
  int rc = 0;
  cholmod_common cc;
  cholmod_start(&cc);
  cc.print = 0;
  cc.error_handler = NULL;
  double *av = btw_malloc(ctx, fe->nnz * sizeof *av);
  if (!av) {
    cholmod_finish(&cc);
    return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  }
  for (size_t q = 0; q < fe->nnz; q++) av[q] = fe->kv[q] - sigma * fe->mv[q];
  cholmod_sparse A = {0};
  A.nrow = A.ncol = n;
  A.nzmax = fe->nnz;
  A.p = fe->cp;
  A.i = fe->ri;
  A.x = av;
  A.stype = 1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  cholmod_factor *L = cholmod_analyze(&A, &cc);
  if (!L || !cholmod_factorize(&A, L, &cc) || cc.status != CHOLMOD_OK) {
    rc = btw_fail(ctx, BTW_ENUMERIC,
                  "sparse eigensolver: K - sigma*M is not positive definite (the model has a "
                  "mechanism or an unsupported rigid-body motion)");
    cholmod_free_factor(&L, &cc);
    cholmod_finish(&cc);
    btw_free(av);
    return rc;
  }
  cholmod_dense *B = cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, &cc);
  cholmod_dense *X = NULL, *Y = NULL, *E = NULL;

  /* DOFs without mass (zero diagonal of M) have infinite eigenvalues and add
   * nothing to the range of OP: the Krylov space is at most n_mass wide. */
  size_t n_mass = 0;
  for (size_t c = 0; c < n; c++) n_mass += fe->mv[fe->cp[c + 1] - 1] > 0;
  if (nm >= n_mass) {
    rc = btw_fail(ctx, BTW_EINVAL,
                  "sparse eigensolver: %zu modes requested but only %zu DOFs carry mass", nm, n_mass);
    cholmod_free_factor(&L, &cc);
    cholmod_finish(&cc);
    btw_free(av);
    return rc;
  }
  a_int nev = (a_int)nm, ncv = (a_int)(2 * nm + 20 < n_mass ? 2 * nm + 20 : n_mass);
  a_int lworkl = ncv * (ncv + 8), ido = 0, info = 0;
  a_int iparam[11] = {0}, ipntr[11] = {0};
  iparam[0] = 1, iparam[2] = 3000, iparam[6] = 3;
  double *resid = btw_calloc(ctx, n, sizeof *resid), *v = btw_malloc(ctx, n * (size_t)ncv * sizeof *v);
  double *workd = btw_malloc(ctx, 3 * n * sizeof *workd), *workl = btw_malloc(ctx, (size_t)lworkl * sizeof *workl);
  double *d = btw_malloc(ctx, (size_t)nev * sizeof *d);
  a_int *select = btw_calloc(ctx, (size_t)ncv, sizeof *select);
  if (!B || !resid || !v || !workd || !workl || !d || !select) {
    rc = btw_fail(ctx, BTW_ENOMEM, "out of memory");
    goto done;
  }
  /* A deterministic start vector (ARPACK's own is random across calls). */
  for (size_t i = 0; i < n; i++) resid[i] = 1.0 + 0.5 * sin(0.7 * (double)i);
  info = 1;
  for (;;) {
    dsaupd_c(&ido, "G", (a_int)n, "LM", nev, 0.0, resid, ncv, v, (a_int)n, iparam, ipntr, workd,
             workl, lworkl, &info);
    if (ido == -1 || ido == 1) {
      double *xin = workd + ipntr[0] - 1, *yout = workd + ipntr[1] - 1;
      double *bx = B->x;
      if (ido == -1) symv(fe, fe->mv, xin, bx);
      else memcpy(bx, workd + ipntr[2] - 1, n * sizeof *bx);
      if (!cholmod_solve2(CHOLMOD_A, L, B, NULL, &X, NULL, &Y, &E, &cc)) {
        rc = btw_fail(ctx, BTW_ENUMERIC, "sparse eigensolver: CHOLMOD solve failed");
        goto done;
      }
      memcpy(yout, X->x, n * sizeof *yout);
    } else if (ido == 2) {
      symv(fe, fe->mv, workd + ipntr[0] - 1, workd + ipntr[1] - 1);
    } else {
      break;
    }
  }
  if (info < 0 || (info == 1 && iparam[4] < nev)) {
    rc = btw_fail(ctx, BTW_ENUMERIC,
                  "sparse eigensolver: ARPACK dsaupd failed (info = %d, %d of %d modes converged)",
                  (int)info, (int)iparam[4], (int)nev);
    goto done;
  }
  dseupd_c(1, "A", select, d, out->phi, (a_int)n, sigma, "G", (a_int)n, "LM", nev, 0.0, resid,
           ncv, v, (a_int)n, iparam, ipntr, workd, workl, lworkl, &info);
  if (info != 0) {
    rc = btw_fail(ctx, BTW_ENUMERIC, "sparse eigensolver: ARPACK dseupd failed (info = %d)",
                  (int)info);
    goto done;
  }
  /* ascending order (insertion sort of the pairs; nev is small) */
  for (size_t k = 0; k < nm; k++) out->omega2[k] = d[k];
  for (size_t k = 1; k < nm; k++)
    for (size_t j = k; j > 0 && out->omega2[j] < out->omega2[j - 1]; j--) {
      double t = out->omega2[j];
      out->omega2[j] = out->omega2[j - 1], out->omega2[j - 1] = t;
      for (size_t i = 0; i < n; i++) {
        double s = out->phi[j * n + i];
        out->phi[j * n + i] = out->phi[(j - 1) * n + i], out->phi[(j - 1) * n + i] = s;
      }
    }
done:
  cholmod_free_dense(&B, &cc);
  cholmod_free_dense(&X, &cc);
  cholmod_free_dense(&Y, &cc);
  cholmod_free_dense(&E, &cc);
  cholmod_free_factor(&L, &cc);
  cholmod_finish(&cc);
  btw_free(av), btw_free(resid), btw_free(v), btw_free(workd), btw_free(workl), btw_free(d), btw_free(select);
  return rc;
}

/* ---- a canonical sign and basis --------------------------------------------
 * The solvers' signs and, within a group of (nearly) equal eigenvalues,
 * their basis depend on round-off (thread count, BLAS kernels): symmetric
 * bridges have mirrored equal maxima, so "the largest component positive"
 * flips from run to run.  The rule here depends on the modes alone:
 *
 *  - Modes whose ω² differ by at most GROUP_TOL (relative, consecutive) form
 *    one group (a single mode is a group of one).
 *  - Probes, in a fixed order: every deck node from the deck's start, its
 *    w (uz), v (uy), r·θ (rx, r = the deck radius) and u (ux); then every
 *    node of the model in node order, ux, uy, uz.
 *  - Within a group of p modes (coefficients a over its basis), walk the
 *    probes: the first whose values, with the directions already chosen
 *    projected out, reach REF_TOL of the group's largest probe value gives
 *    the next direction (the unit combination largest there, positive
 *    there).  Mode 1 of the group is thus the one of largest value at the
 *    first probe that sees the group, positive there; mode 2 the one of
 *    largest value at the next probe that sees the rest, orthogonal to
 *    mode 1; and so on.  For one mode: the first probe at which the mode
 *    reaches REF_TOL of its largest value is positive.
 *
 * A threshold decision changes only if a probe value lies within round-off
 * of REF_TOL·max, and a group only if an eigenvalue gap lies within
 * round-off of GROUP_TOL; both are far from the 1e-7 differences between
 * thread counts.  The rotated modes stay M-orthonormal; their ω² are their
 * Rayleigh quotients (within GROUP_TOL of the solver's). */
#define GROUP_TOL 1e-6
#define REF_TOL 1e-3

typedef struct probe {
  long node;
  int dof;
  double weight;
} probe;

static probe *make_probes(btw_ctx *ctx, const btw_fe *fe, size_t *np) {
  size_t n = 4 * fe->n_deck + 3 * fe->n_nodes, q = 0;
  probe *pr = btw_malloc(ctx, (n ? n : 1) * sizeof *pr);
  if (!pr) return NULL;
  static const int deck_dofs[4] = {2, 1, 3, 0};
  for (size_t j = 0; j < fe->n_deck; j++)
    for (int c = 0; c < 4; c++)
      pr[q++] = (probe){fe->deck[j], deck_dofs[c], deck_dofs[c] == 3 ? fe->deck_radius : 1.0};
  for (size_t j = 0; j < fe->n_nodes; j++)
    for (int d = 0; d < 3; d++) pr[q++] = (probe){(long)j, d, 1.0};
  *np = q;
  return pr;
}

/* Rotate the group of modes k0 … k0+p-1 of m (in place) into the canonical
 * basis; work holds p·p + 2p doubles.  Returns 1 if some direction had no
 * probe that sees it (then completed from unit vectors). */
static int canonical_group(const btw_fe *fe, btw_fe_modes *m, size_t k0, size_t p,
                           const probe *pr, size_t np, double *work, double *tmp) {
  double *a = work, *r = work + p * p, *row = r + p;
  double big = 0;
  for (size_t i = 0; i < np; i++) {
    double s = 0;
    for (size_t q = 0; q < p; q++) {
      double v = pr[i].weight * btw_fe_mode_dof(fe, m, k0 + q, pr[i].node, pr[i].dof);
      s += v * v;
    }
    big = fmax(big, sqrt(s));
  }
  size_t got = 0;
  int incomplete = 0;
  for (size_t i = 0; i < np && got < p && big > 0; i++) {
    for (size_t q = 0; q < p; q++)
      row[q] = pr[i].weight * btw_fe_mode_dof(fe, m, k0 + q, pr[i].node, pr[i].dof);
    memcpy(r, row, p * sizeof *r);
    for (int pass = 0; pass < 2; pass++) /* Gram–Schmidt twice: orthogonal to rounding */
      for (size_t g = 0; g < got; g++) {
        double d = 0;
        for (size_t q = 0; q < p; q++) d += a[g * p + q] * r[q];
        for (size_t q = 0; q < p; q++) r[q] -= d * a[g * p + q];
      }
    double nr = 0;
    for (size_t q = 0; q < p; q++) nr += r[q] * r[q];
    nr = sqrt(nr);
    if (nr < REF_TOL * big) continue;
    for (size_t q = 0; q < p; q++) a[got * p + q] = r[q] / nr;
    got++;
  }
  for (size_t e = 0; got < p && e < p; e++) { /* directions no probe sees: rotations only */
    incomplete = 1;
    memset(r, 0, p * sizeof *r);
    r[e] = 1;
    for (int pass = 0; pass < 2; pass++)
      for (size_t g = 0; g < got; g++) {
        double d = 0;
        for (size_t q = 0; q < p; q++) d += a[g * p + q] * r[q];
        for (size_t q = 0; q < p; q++) r[q] -= d * a[g * p + q];
      }
    double nr = 0;
    for (size_t q = 0; q < p; q++) nr += r[q] * r[q];
    nr = sqrt(nr);
    if (nr < 1e-6) continue;
    for (size_t q = 0; q < p; q++) a[got * p + q] = r[q] / nr;
    got++;
  }
  /* Ψ = Φ_group · Aᵀ, column by column through tmp (n × p) */
  size_t n = m->n_eq;
  for (size_t g = 0; g < p; g++) {
    double *t = tmp + g * n;
    memset(t, 0, n * sizeof *t);
    for (size_t q = 0; q < p; q++) {
      double c = a[g * p + q];
      if (c == 0) continue;
      const double *ph = m->phi + (k0 + q) * n;
      for (size_t i = 0; i < n; i++) t[i] += c * ph[i];
    }
  }
  memcpy(m->phi + k0 * n, tmp, p * n * sizeof *tmp);
  return incomplete;
}

static int canonicalise(btw_ctx *ctx, btw_fe *fe, btw_fe_modes *m, size_t nm_keep) {
  size_t np = 0, n = m->n_eq, nm = m->n_modes;
  probe *pr = make_probes(ctx, fe, &np);
  size_t pmax = 1;
  for (size_t k = 0, k1; k < nm; k = k1) {
    for (k1 = k + 1; k1 < nm && m->omega2[k1] - m->omega2[k1 - 1] <= GROUP_TOL * m->omega2[k1 - 1]; k1++)
      ;
    if (k1 - k > pmax) pmax = k1 - k;
  }
  double *work = btw_malloc(ctx, (pmax * pmax + 2 * pmax) * sizeof *work);
  double *tmp = btw_malloc(ctx, pmax * n * sizeof *tmp);
  if (!pr || !work || !tmp) {
    btw_free(pr), btw_free(work), btw_free(tmp);
    return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  }
  for (size_t k = 0, k1; k < nm; k = k1) {
    for (k1 = k + 1; k1 < nm && m->omega2[k1] - m->omega2[k1 - 1] <= GROUP_TOL * m->omega2[k1 - 1]; k1++)
      ;
    size_t p = k1 - k;
    if (k < nm_keep && canonical_group(fe, m, k, p, pr, np, work, tmp))
      btw_debug(ctx, "modes %zu-%zu: a direction of the group moves no probed DOF (its basis "
                     "there is the solver's)", k + 1, k1);
    if (p > 1) {
      for (size_t q = k; q < k1; q++) { /* Rayleigh quotients of the rotated modes */
        double *ph = m->phi + q * n, sk = 0, sm = 0;
        symv(fe, fe->kv, ph, tmp);
        for (size_t i = 0; i < n; i++) sk += ph[i] * tmp[i];
        symv(fe, fe->mv, ph, tmp);
        for (size_t i = 0; i < n; i++) sm += ph[i] * tmp[i];
        m->omega2[q] = sk / sm;
      }
      if (k < nm_keep && k1 >= nm && nm > nm_keep)
        btw_warn(ctx, "modes %zu-%zu have equal frequencies (%.6g Hz) and the group may go on "
                      "past the modes computed: their basis is not canonical; ask for more modes",
                 k + 1, k1, sqrt(m->omega2[k]) / (2 * M_PI));
    }
  }
  btw_free(pr), btw_free(work), btw_free(tmp);
  return 0;
}

int btw_fe_solve(btw_ctx *ctx, btw_fe *fe, size_t nm, int method, btw_fe_modes **out) {
  *out = NULL;
  int rc = btw_fe_assemble_(ctx, fe);
  if (rc) return rc;
  size_t n = fe->n_eq;
  if (nm < 1 || nm > n)
    return btw_fail(ctx, BTW_EINVAL, "%zu modes requested: expected 1 to %zu (the equations)", nm,
                    n);
  int automatic = method == BTW_EIGEN_AUTO;
  if (automatic) method = (n <= 1500 || nm * 3 > n) ? BTW_EIGEN_DENSE : BTW_EIGEN_SPARSE;
  /* Two modes more than asked, where the model has them, so a group of equal
   * frequencies at the cut is seen whole (canonicalise). */
  size_t n_mass = 0;
  for (size_t c = 0; c < n; c++) n_mass += fe->mv[fe->cp[c + 1] - 1] > 0;
  size_t ns = nm;
  while (ns < nm + 2 && ns < n && ns + 1 < n_mass) ns++;
  btw_fe_modes *m = btw_calloc(ctx, 1, sizeof *m);
  if (!m) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  m->n_eq = n, m->n_modes = ns, m->method = method;
  m->omega2 = btw_malloc(ctx, ns * sizeof *m->omega2);
  m->phi = btw_malloc(ctx, n * ns * sizeof *m->phi);
  if (!m->omega2 || !m->phi) {
    btw_fe_modes_destroy(m);
    return btw_fail(ctx, BTW_ENOMEM, "out of memory for %zu modes of %zu equations", ns, n);
  }
  double t0 = btw_now_s();
  rc = method == BTW_EIGEN_DENSE ? btw_eigen_dense_(ctx, fe, ns, m) : btw_eigen_sparse_(ctx, fe, ns, m);
  /* A DOF without mass (e.g. no torsional inertia) makes M singular: the
   * dense reduction needs M > 0, shift-invert Lanczos only M >= 0. */
  if (rc == BTW_ENUMERIC && automatic && method == BTW_EIGEN_DENSE && ns < n) {
    btw_clear_error(ctx);
    m->method = method = BTW_EIGEN_SPARSE;
    rc = btw_eigen_sparse_(ctx, fe, ns, m);
  }
  if (rc) {
    btw_fe_modes_destroy(m);
    return rc;
  }
  /* Mass-normalise (the solvers already do; this removes their rounding). */
  double *mx = btw_malloc(ctx, n * sizeof *mx);
  if (!mx) {
    btw_fe_modes_destroy(m);
    return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  }
  for (size_t k = 0; k < ns; k++) {
    double *p = m->phi + k * n;
    if (!(m->omega2[k] > 0)) {
      double w2 = m->omega2[k];
      btw_free(mx);
      btw_fe_modes_destroy(m);
      return btw_fail(ctx, BTW_ENUMERIC,
                      "mode %zu has omega^2 = %g <= 0: the model has a mechanism (check supports)",
                      k + 1, w2);
    }
    /* ω² as the Rayleigh quotient φᵀKφ/φᵀMφ: its error is second order in
     * the shape's, whichever solver produced it. */
    symv(fe, fe->kv, p, mx);
    double sk = 0;
    for (size_t i = 0; i < n; i++) sk += p[i] * mx[i];
    symv(fe, fe->mv, p, mx);
    double s = 0;
    for (size_t i = 0; i < n; i++) s += p[i] * mx[i];
    m->omega2[k] = sk / s;
    double f = 1 / sqrt(s);
    for (size_t i = 0; i < n; i++) p[i] *= f;
  }
  btw_free(mx);
  /* the sign and, for equal frequencies, the basis by a fixed rule */
  if ((rc = canonicalise(ctx, fe, m, nm))) {
    btw_fe_modes_destroy(m);
    return rc;
  }
  m->n_modes = nm;
  m->seconds = btw_now_s() - t0;
  *out = m;
  return 0;
}

double btw_fe_orthonormality(btw_ctx *ctx, btw_fe *fe, const btw_fe_modes *modes) {
  size_t n = modes->n_eq, nm = modes->n_modes;
  double *mp = btw_malloc(ctx, n * nm * sizeof *mp), worst = 0;
  if (!mp) return btw_fail(ctx, BTW_ENOMEM, "out of memory"), INFINITY;
  for (size_t k = 0; k < nm; k++) symv(fe, fe->mv, modes->phi + k * n, mp + k * n);
  for (size_t a = 0; a < nm; a++)
    for (size_t b = 0; b < nm; b++) {
      double s = 0;
      for (size_t i = 0; i < n; i++) s += modes->phi[a * n + i] * mp[b * n + i];
      worst = fmax(worst, fabs(s - (a == b)));
    }
  btw_free(mp);
  return worst;
}

double btw_fe_mode_dof(const btw_fe *fe, const btw_fe_modes *modes, size_t k, long node, int d) {
  fe_dofmap map;
  btw_fe_dofmap_(fe, node, d, &map);
  double s = 0;
  for (int p = 0; p < map.n; p++) s += map.c[p] * modes->phi[k * modes->n_eq + (size_t)map.eq[p]];
  return s;
}

int btw_fe_modal(btw_ctx *ctx, btw_fe *fe, const btw_fe_modes *modes, btw_modal **out) {
  *out = NULL;
  if (fe->n_deck < 2) return btw_fail(ctx, BTW_EINVAL, "the FE model has no deck line");
  size_t n = fe->n_deck, nm = modes->n_modes;
  /* Slopes from rotations only when every beam along the deck line is
   * Euler–Bernoulli (for Timoshenko beams the rotation is not the slope). */
  int slopes = 1;
  for (size_t e = 0; e < fe->n_beams; e++) {
    const fe_beam *b = &fe->beams[e];
    int on1 = 0, on2 = 0;
    for (size_t j = 0; j < n; j++) on1 |= fe->deck[j] == b->n1, on2 |= fe->deck[j] == b->n2;
    if (on1 && on2 && (b->s.Ay > 0 || b->s.Az > 0)) slopes = 0;
  }
  unsigned comps = BTW_COMP_WVT | (slopes ? BTW_COMP_DW | BTW_COMP_DV : 0);
  size_t nc = slopes ? 5 : 3;
  double *x = btw_malloc(ctx, n * sizeof *x), *tab = btw_malloc(ctx, n * nc * nm * sizeof *tab);
  double *f = btw_malloc(ctx, nm * sizeof *f);
  int *type = btw_malloc(ctx, nm * sizeof *type);
  if (!x || !tab || !f || !type) {
    btw_free(x), btw_free(tab), btw_free(f), btw_free(type);
    return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  }
  for (size_t j = 0; j < n; j++) x[j] = fe->xyz[3 * fe->deck[j]] - fe->deck_x0;
  double r = fe->deck_radius;
  for (size_t k = 0; k < nm; k++) {
    f[k] = sqrt(modes->omega2[k]) / (2 * M_PI);
    double e[4] = {0, 0, 0, 0}, deck_max = 0, all_max = 0;
    for (size_t j = 0; j < n; j++) {
      long nd = fe->deck[j];
      double u = btw_fe_mode_dof(fe, modes, k, nd, 0), v = btw_fe_mode_dof(fe, modes, k, nd, 1);
      double w = btw_fe_mode_dof(fe, modes, k, nd, 2), t = btw_fe_mode_dof(fe, modes, k, nd, 3);
      double *row = tab + j * nc * nm;
      row[0 * nm + k] = w, row[1 * nm + k] = v, row[2 * nm + k] = t;
      if (slopes) {
        row[3 * nm + k] = -btw_fe_mode_dof(fe, modes, k, nd, 4); /* dw/dx = −ry */
        row[4 * nm + k] = btw_fe_mode_dof(fe, modes, k, nd, 5);  /* dv/dx = rz */
      }
      e[0] += w * w, e[1] += v * v, e[2] += r * r * t * t, e[3] += u * u;
      deck_max = fmax(deck_max, fmax(fmax(fabs(u), fabs(v)), fmax(fabs(w), fabs(r * t))));
    }
    for (size_t j = 0; j < fe->n_nodes; j++)
      for (int d = 0; d < 3; d++) all_max = fmax(all_max, fabs(btw_fe_mode_dof(fe, modes, k, (long)j, d)));
    int best = 0;
    for (int c = 1; c < 4; c++)
      if (e[c] > e[best]) best = c;
    type[k] = deck_max < 0.1 * all_max ? BTW_MODE_OTHER : best;
  }
  btw_modal_spec s = {.n_nodes = n, .n_modes = nm, .comps = comps, .x = x, .table = tab,
                      .freq_hz = f, .type = type, .radius_m = r};
  int rc = btw_modal_create(ctx, &s, NULL, out);
  btw_free(x), btw_free(tab), btw_free(f), btw_free(type);
  return rc;
}

int btw_fe_export_tables(btw_ctx *ctx, const btw_fe *fe, const btw_fe_modes *modes,
                         const char *nodes_file, const char *modes_file, const char *freqs_file) {
  FILE *a = fopen(nodes_file, "w"), *b = fopen(modes_file, "w"), *c = fopen(freqs_file, "w");
  int rc = 0;
  if (!a || !b || !c) {
    rc = btw_fail(ctx, BTW_EIO, "cannot write the FE tables %s, %s, %s", nodes_file, modes_file,
                  freqs_file);
    goto done;
  }
  fprintf(a, "# node, X, Y, Z (m)\n");
  for (size_t j = 0; j < fe->n_nodes; j++)
    fprintf(a, "%zu, %.17g, %.17g, %.17g\n", j + 1, fe->xyz[3 * j], fe->xyz[3 * j + 1],
            fe->xyz[3 * j + 2]);
  fprintf(b, "# mode, node, UX, UY, UZ, ROTX, ROTY, ROTZ (mass-normalised)\n");
  fprintf(c, "# mode, frequency (Hz), modal mass (kg)\n");
  for (size_t k = 0; k < modes->n_modes; k++) {
    fprintf(c, "%zu, %.17g, 1\n", k + 1, sqrt(modes->omega2[k]) / (2 * M_PI));
    for (size_t j = 0; j < fe->n_nodes; j++) {
      fprintf(b, "%zu, %zu", k + 1, j + 1);
      for (int d = 0; d < 6; d++) fprintf(b, ", %.17g", btw_fe_mode_dof(fe, modes, k, (long)j, d));
      fputc('\n', b);
    }
  }
  if (ferror(a) || ferror(b) || ferror(c)) rc = btw_fail(ctx, BTW_EIO, "writing the FE tables failed");
done:
  if (a) fclose(a);
  if (b) fclose(b);
  if (c) fclose(c);
  return rc;
}
