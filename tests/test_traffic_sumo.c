/* test_traffic_sumo.c — SUMO under the rule, end to end through libsumo.
 *
 * The reference for positions is ref_nasch.h (not the module's own rule):
 * it starts from SUMO's first frame and steps with the same "traffic/rule"
 * stream; SUMO's positions must equal its cells at every whole second
 * (tolerance 1e-6 m: SUMO's Euler update moves exactly v·Δt), and SUMO must
 * report no collision (collision.action warn + collision-output) and no
 * teleport.
 */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "ref_nasch.h"
#include "traffic.h"

static const char *jinyu_ring = BTW_SOURCE_DIR "/sumo_scenarios/jinyu/jinyu.sumocfg";
static const char *jinyu_open = BTW_SOURCE_DIR "/sumo_scenarios/jinyu_open/jinyu_open.sumocfg";

static void base_config(btw_traffic_config *tc, const char *sumocfg, double rho) {
  btw_traffic_config_defaults(tc);
  tc->sumocfg = btw_strdup(NULL, sumocfg);
  static const char *edges[] = {"approach_in", "bridge", "approach_out"};
  tc->n_route_edges = 3;
  tc->route_edges = btw_calloc(NULL, 3, sizeof *tc->route_edges);
  for (int i = 0; i < 3; i++) tc->route_edges[i] = btw_strdup(NULL, edges[i]);
  static const char *cls[] = {"heavy_truck", "light_truck", "sedan"};
  static const double share[] = {0.2, 0.2, 0.6};
  tc->n_classes = 3;
  for (int i = 0; i < 3; i++) tc->class_vtype[i] = btw_strdup(NULL, cls[i]), tc->class_share[i] = share[i];
  tc->occupancy = rho;
  tc->warmup_steps = 0;
  tc->steps = 200;
  tc->rule.p_change = 0.9; /* exercise the lane-change draw too */
}

static int count_collision_elements(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[4096];
  int n = 0;
  while (fgets(line, sizeof line, f)) n += strstr(line, "<collision ") != NULL;
  fclose(f);
  return n;
}

/* Run the ring and compare SUMO's frames with the reference CA.  With a
 * warm-up the rule runs it alone and SUMO receives the vehicles two steps
 * before its end: the frames must not show the seam. */
static void ring_matches_reference(int substeps, int use_traci, long warmup) {
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  ctx.seed = 17;
  btw_traffic_config tc;
  base_config(&tc, jinyu_ring, 0.30);
  tc.substeps = substeps;
  tc.use_traci = use_traci;
  tc.warmup_steps = warmup;
  char coll[] = "/tmp/btw_collisions_XXXXXX";
  int fd = mkstemp(coll);
  assert_true(fd >= 0);
  tc.collision_output = btw_strdup(NULL, coll);
  btw_traffic *t = NULL;
  if (btw_traffic_create(&ctx, &tc, &t)) fail_msg("%s", ctx.message);
  const int L = btw_traffic_cells(t);
  assert_int_equal(L, 429);
  assert_int_equal(btw_traffic_lanes(t), 2);
  const btw_traffic_frame *f = NULL;
  static ref_state R;
  ref_params P = {.L = L, .lanes = 2, .periodic = 1, .vmax = tc.rule.v_max, .lane_change = 1,
                  .p = tc.rule.p_slow, .l1 = tc.rule.lambda1, .l2 = tc.rule.lambda2,
                  .pc = tc.rule.p_change};
  gsl_rng *rr = btw_rng_create(&ctx, "traffic/rule");
  size_t n0 = 0;
  long cells_occupied = 0;
  double last_s[REF_MAXV];
  int rc;
  while ((rc = btw_traffic_step(&ctx, t, &f)) == 0) {
    if (!f->at_rule_step) {
      /* between whole seconds: linear motion at the commanded speed */
      for (size_t i = 0; i < f->n; i++) {
        double moved = f->s_m[i] - last_s[i];
        if (moved < -1000) moved += btw_traffic_length_m(t);
        if (fabs(moved - f->v_mps[i] / substeps) > 1e-6)
          fail_msg("t=%g vehicle %d moved %g m in a substep at %g m/s", f->t_s, f->id[i], moved,
                   f->v_mps[i]);
        last_s[i] = f->s_m[i];
      }
      continue;
    }
    if (f->rule_step == 0) {
      /* the vehicles as SUMO inserted them start the reference */
      n0 = f->n;
      R.n = (int)f->n;
      for (size_t i = 0; i < f->n; i++) {
        long front = lround(f->s_m[i] / 7.5) - 1;
        R.front[i] = (int)(((front % L) + L) % L);
        R.len[i] = f->len_cells[i];
        R.lane[i] = f->lane[i];
        R.v[i] = R.vp[i] = 0;
        cells_occupied += f->len_cells[i];
      }
    } else {
      ref_step(&P, &R, rr);
    }
    assert_int_equal(f->n, n0); /* vehicles conserved on the ring */
    for (size_t i = 0; i < f->n; i++) {
      double s = fmod(f->s_m[i], btw_traffic_length_m(t));
      double expect = (R.front[i] + 1) * 7.5;
      if (fabs(s - expect) > 1e-6 && fabs(s - expect + btw_traffic_length_m(t)) > 1e-6)
        fail_msg("t=%g vehicle %d: SUMO at %.6f m, reference cell %d (%.1f m)", f->t_s, f->id[i],
                 s, R.front[i], expect);
      assert_int_equal(f->lane[i], R.lane[i]);
      assert_true(fabs(f->v_mps[i] - R.v[i] * 7.5) < 1e-9);
      last_s[i] = f->s_m[i];
    }
  }
  assert_true(rc > 0);
  assert_true(fabs((double)cells_occupied / (2.0 * L) - 0.30) < 0.5 / (2.0 * L) + 1e-12);
  assert_int_equal(btw_traffic_collisions(t), 0);
  assert_int_equal(btw_traffic_teleports(t), 0);
  btw_traffic_destroy(t);
  assert_int_equal(count_collision_elements(coll), 0);
  close(fd);
  unlink(coll);
  btw_rng_destroy(rr);
  btw_traffic_config_clear(&tc);
}

static void test_ring_positions_equal_reference_cells(void **state) {
  (void)state;
  ring_matches_reference(1, 0, 0);
}

static void test_rule_alone_in_the_warmup(void **state) {
  (void)state;
  ring_matches_reference(1, 0, 40);
  ring_matches_reference(10, 0, 40);
}

static void test_substeps_linear_between_seconds(void **state) {
  (void)state;
  ring_matches_reference(10, 0, 0);
}

static void test_libtraci_backend(void **state) {
  (void)state;
  ring_matches_reference(1, 1, 0);
  ring_matches_reference(1, 1, 40);
}

static unsigned long long run_hash(uint64_t seed, const char *cfg, int boundary, long steps) {
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  ctx.seed = seed;
  btw_traffic_config tc;
  base_config(&tc, cfg, 0.15);
  tc.boundary = boundary;
  tc.rule.periodic = boundary == BTW_BOUNDARY_PERIODIC;
  tc.steps = steps;
  btw_traffic *t = NULL;
  if (btw_traffic_create(&ctx, &tc, &t)) fail_msg("%s", ctx.message);
  const btw_traffic_frame *f;
  unsigned long long h = 1469598103934665603ULL;
  size_t max_n = 0;
  while (btw_traffic_step(&ctx, t, &f) == 0) {
    if (f->n > max_n) max_n = f->n;
    for (size_t i = 0; i < f->n; i++) {
      long q = lround(f->s_m[i] * 1000) * 31 + f->lane[i] * 7 + f->id[i];
      h = (h ^ (unsigned long long)q) * 1099511628211ULL;
      if (boundary == BTW_BOUNDARY_OPEN) {
        double c = f->s_m[i] / 7.5;
        assert_true(fabs(c - round(c)) < 1e-6); /* on the cell grid */
      }
    }
  }
  assert_int_equal(btw_traffic_collisions(t), 0);
  assert_int_equal(btw_traffic_teleports(t), 0);
  if (boundary == BTW_BOUNDARY_OPEN) assert_true(max_n > 20); /* the flows filled the road */
  btw_traffic_destroy(t);
  btw_traffic_config_clear(&tc);
  return h;
}

static void test_same_seed_same_run(void **state) {
  (void)state;
  unsigned long long a = run_hash(3, jinyu_ring, BTW_BOUNDARY_PERIODIC, 100);
  unsigned long long b = run_hash(3, jinyu_ring, BTW_BOUNDARY_PERIODIC, 100);
  unsigned long long c = run_hash(4, jinyu_ring, BTW_BOUNDARY_PERIODIC, 100);
  assert_true(a == b);
  assert_true(a != c);
}

static void test_open_boundary(void **state) {
  (void)state;
  unsigned long long a = run_hash(3, jinyu_open, BTW_BOUNDARY_OPEN, 300);
  unsigned long long b = run_hash(3, jinyu_open, BTW_BOUNDARY_OPEN, 300);
  assert_true(a == b);
}

static void expect_create_error(btw_traffic_config *tc, const char *needle) {
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_traffic *t = NULL;
  int rc = btw_traffic_create(&ctx, tc, &t);
  assert_true(rc < 0);
  assert_null(t);
  if (!strstr(ctx.message, needle)) fail_msg("message '%s' lacks '%s'", ctx.message, needle);
}

static void test_bad_inputs(void **state) {
  (void)state;
  btw_traffic_config tc;
  base_config(&tc, jinyu_ring, 0.3);
  btw_free(tc.class_vtype[2]);
  tc.class_vtype[2] = btw_strdup(NULL, "tram");
  expect_create_error(&tc, "class vType 'tram' is not a vType of");
  btw_traffic_config_clear(&tc);

  base_config(&tc, jinyu_ring, 0.3);
  tc.n_route_edges = 2; /* approach_in + bridge = 2209 m: not whole cells */
  btw_free(tc.route_edges[2]);
  tc.route_edges[2] = NULL;
  expect_create_error(&tc, "must be a whole number of cells");
  tc.n_route_edges = 3;
  tc.route_edges[2] = btw_strdup(NULL, "nowhere");
  expect_create_error(&tc, "route edge 'nowhere' is not in the SUMO network");
  btw_traffic_config_clear(&tc);

  base_config(&tc, BTW_SOURCE_DIR "/tests/data/traffic/missing.sumocfg", 0.3);
  expect_create_error(&tc, "missing.sumocfg: cannot open SUMO configuration");
  btw_traffic_config_clear(&tc);

  base_config(&tc, jinyu_open, 0.3);
  tc.boundary = BTW_BOUNDARY_OPEN;
  tc.substeps = 10;
  expect_create_error(&tc, "substeps = 10");
  btw_traffic_config_clear(&tc);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ring_positions_equal_reference_cells),
      cmocka_unit_test(test_substeps_linear_between_seconds),
      cmocka_unit_test(test_rule_alone_in_the_warmup),
      cmocka_unit_test(test_libtraci_backend),
      cmocka_unit_test(test_same_seed_same_run),
      cmocka_unit_test(test_open_boundary),
      cmocka_unit_test(test_bad_inputs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
