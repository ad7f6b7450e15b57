/* test_solver_faults.c — numerical failure is found within one traffic
 * step (1 s) and named: a runaway load (displacement past the limit: the
 * vehicle, the DOF and the time), a NaN
 * load, and a vehicle lifted off the road on every wheel by a steady lift
 * only 30 % above its weight, which stays far below the displacement limit
 * for seconds and is caught by the contact check (airborne_limit_s, 1 s).
 * Reference: free flight under (1.3 - 1) g rises 0.5 * 0.3 * 9.81 * t^2 =
 * 1.5 m in 1 s, far below the 10 m displacement limit.
 * And a NaN modal force under full (K_add) bridge matrices: LAPACKE_dgetrs
 * refuses it (its NaN check, info -8) and the solver says so. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include "solver_test_util.h"

typedef struct fault {
  double t0;   /* s, the fault starts */
  int kind;    /* 0 runaway, 1 NaN, 2 lift */
  double lift; /* N */
} fault;

static int faulty(void *ud, int id, const btw_vehicle *model, double t, const btw_solver_kin *kin, double x_deck,
                  double wrench[6]) {
  (void)id, (void)model, (void)kin, (void)x_deck;
  const fault *f = ud;
  if (t <= f->t0) return 0;
  wrench[2] = f->kind == 0 ? 1e9 : f->kind == 1 ? NAN : f->lift;
  return 0;
}

/* Run a sedan at 20 m/s on a rigid smooth road with the fault; the time of
 * the failure (the t = in the message) and the status. */
static int run_fault(fault *f, double limit_s, double *t_fail, char *msg, size_t cap) {
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_vtype_set set;
  memset(&set, 0, sizeof set);
  assert_int_equal(btw_vtypes_load(&ctx, VT_SHIPPED, &set), 0);
  btw_vehicle *v = NULL;
  assert_int_equal(btw_vehicle_create(&ctx, btw_vtype_find(&set, "sedan"), NULL, &v), 0);
  if (f->kind == 2) f->lift = 1.3 * v->mass * 9.81;
  btw_solver_params p;
  btw_solver_params_default(&p);
  p.n_lanes = 1;
  p.dt = 0.01;
  if (limit_s > 0) p.airborne_limit_s = limit_s;
  btw_solver_loads loads = {.vehicle = faulty, .ud = f};
  btw_solver *s = NULL;
  assert_int_equal(btw_solver_create(&ctx, &p, NULL, NULL, &loads, &s), 0);
  btw_solver_input in = {.id = 7, .model = v, .kin = {.s = 0, .v = 20}};
  assert_int_equal(btw_solver_start(&ctx, s, 0, 1, &in), 0);
  int rc = 0;
  for (long k = 1; k <= 600 && !rc; k++) { /* 6 s */
    in.kin.s = 20 * k * 0.01;
    rc = btw_solver_step(&ctx, s, 1, &in);
  }
  snprintf(msg, cap, "%s", rc ? ctx.message : "");
  const char *at = strstr(msg, "at t = ");
  *t_fail = at ? atof(at + 7) : INFINITY;
  printf("fault %d: %s\n", f->kind, msg);
  btw_solver_destroy(s);
  btw_vehicle_destroy(v);
  btw_vtypes_clear(&set);
  return rc;
}

static void test_runaway_within_a_step(void **state) {
  (void)state;
  fault f = {.t0 = 0.5, .kind = 0};
  double t;
  char msg[BTW_MSG_MAX];
  assert_int_equal(run_fault(&f, 0, &t, msg, sizeof msg), BTW_ENUMERIC);
  assert_true(t > 0.5 && t <= 1.5); /* within one traffic step of the fault */
  assert_non_null(strstr(msg, "vehicle 7 (vType 'sedan') diverged"));
  assert_non_null(strstr(msg, "mass.z")); /* the DOF that ran away */
  assert_non_null(strstr(msg, "t = 0.5")); /* and when */
  assert_non_null(strstr(msg, "check the time step"));
}

static void test_nan_at_once(void **state) {
  (void)state;
  fault f = {.t0 = 0.5, .kind = 1};
  double t;
  char msg[BTW_MSG_MAX];
  assert_int_equal(run_fault(&f, 0, &t, msg, sizeof msg), BTW_ENUMERIC);
  assert_true(t > 0.5 && t <= 0.5 + 0.02); /* the substep after the NaN, or the next */
  assert_non_null(strstr(msg, "vehicle 7"));
}

static void test_contact_lost_everywhere(void **state) {
  (void)state;
  fault f = {.t0 = 0.5, .kind = 2};
  double t;
  char msg[BTW_MSG_MAX];
  assert_int_equal(run_fault(&f, 0, &t, msg, sizeof msg), BTW_ENUMERIC);
  /* lifted a few substeps after 0.5 s; flagged 1 s later, within one traffic step of that */
  assert_true(t > 1.5 && t <= 2.6);
  assert_non_null(strstr(msg, "vehicle 7 (vType 'sedan') lost contact on every wheel for"));
  assert_non_null(strstr(msg, "check the time step, the vType's tyre and suspension parameters"));
  /* without the contact check (a 3 s limit) only the displacement limit
   * stops it, more than a traffic step later: the check is what finds it */
  double t2;
  assert_int_equal(run_fault(&f, 3, &t2, msg, sizeof msg), BTW_ENUMERIC);
  assert_non_null(strstr(msg, "diverged"));
  assert_true(t2 > t + 1);
}

/* The bridge's solve with full matrices (K_add given: Keff is factored and
 * solved by LAPACKE_dgetrs), under a modal force that turns NaN at t_nan:
 * LAPACKE's NaN check refuses the right-hand side (info -8), which must end
 * the run naming the solve, not be ignored.  method: fast or decoupled;
 * t_nan < 0: NaN from the start (the static equilibrium's solve). */
typedef struct nan_deck {
  double t_nan;
} nan_deck;

static int nan_force(void *ud, double t, const double *q, const double *qd, double *f) {
  (void)q, (void)qd;
  const nan_deck *d = ud;
  f[1] += t >= d->t_nan ? NAN : 1e3;
  return 0;
}

static int run_nan_deck(int method, double t_nan, char *msg, size_t cap) {
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_modal *m = ss_beam(&ctx, 40, 1e10, 1e4, 3, 41, 0.01);
  assert_non_null(m);
  double K_add[9] = {0};
  K_add[1] = K_add[3] = 0.1; /* a small coupling of modes 1 and 2 [1/s²] */
  nan_deck d = {.t_nan = t_nan};
  btw_solver_loads loads = {.deck_force = nan_force, .ud = &d, .K_add = K_add};
  btw_solver_params p;
  btw_solver_params_default(&p);
  p.n_lanes = 1;
  p.dt = 0.01;
  p.method = method;
  btw_solver *s = NULL;
  assert_int_equal(btw_solver_create(&ctx, &p, m, NULL, &loads, &s), 0);
  /* a sedan on the deck from the start (the static equilibrium solves
   * only with vehicles on the deck) */
  btw_vtype_set set;
  memset(&set, 0, sizeof set);
  assert_int_equal(btw_vtypes_load(&ctx, VT_SHIPPED, &set), 0);
  btw_vehicle *v = NULL;
  assert_int_equal(btw_vehicle_create(&ctx, btw_vtype_find(&set, "sedan"), NULL, &v), 0);
  btw_solver_input in = {.id = 7, .model = v, .kin = {.s = 10, .v = 20}};
  int rc = btw_solver_start(&ctx, s, 0, 1, &in);
  for (long k = 1; k <= 100 && !rc; k++) {
    in.kin.s = 10 + 20 * k * 0.01;
    rc = btw_solver_step(&ctx, s, 1, &in);
  }
  snprintf(msg, cap, "%s", rc ? ctx.message : "");
  printf("NaN deck force (method %d, t %g): %s\n", method, t_nan, msg);
  btw_solver_destroy(s);
  btw_vehicle_destroy(v);
  btw_vtypes_clear(&set);
  btw_modal_destroy(m);
  return rc;
}

static void test_getrs_nan(void **state) {
  (void)state;
  char msg[BTW_MSG_MAX];
  assert_int_equal(run_nan_deck(BTW_SOLVER_FAST, 0.5, msg, sizeof msg), BTW_ENUMERIC);
  assert_non_null(strstr(msg, "LAPACKE_dgetrs (the bridge's Newmark step) returned -8 at t = 0.5"));
  assert_non_null(strstr(msg, "modal forces are not finite"));
  assert_non_null(strstr(msg, "check the time step"));
  assert_int_equal(run_nan_deck(BTW_SOLVER_DECOUPLED, 0.5, msg, sizeof msg), BTW_ENUMERIC);
  assert_non_null(strstr(msg, "LAPACKE_dgetrs (the bridge's Newmark step) returned -8 at t = 0.5"));
  assert_int_equal(run_nan_deck(BTW_SOLVER_FAST, -1, msg, sizeof msg), BTW_ENUMERIC);
  assert_non_null(strstr(msg, "LAPACKE_dgetrs (the static equilibrium of the start) returned -8 at t = 0.0000 s"));
  /* finite forces: no failure (the seam is the NaN, nothing else) */
  assert_int_equal(run_nan_deck(BTW_SOLVER_FAST, 1e9, msg, sizeof msg), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_runaway_within_a_step), cmocka_unit_test(test_nan_at_once),
                                     cmocka_unit_test(test_contact_lost_everywhere), cmocka_unit_test(test_getrs_nan)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
