/* test_solver_faults.c — numerical failure is found within one traffic
 * step (1 s) and named: a runaway load (displacement past the limit), a NaN
 * load, and a vehicle lifted off the road on every wheel by a steady lift
 * only 30 % above its weight, which stays far below the displacement limit
 * for seconds and is caught by the contact check (airborne_limit_s, 1 s).
 * Reference: free flight under (1.3 - 1) g rises 0.5 * 0.3 * 9.81 * t^2 =
 * 1.5 m in 1 s, far below the 10 m displacement limit. */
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

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_runaway_within_a_step), cmocka_unit_test(test_nan_at_once),
                                     cmocka_unit_test(test_contact_lost_everywhere)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
