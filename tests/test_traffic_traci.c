/* test_traffic_traci.c — the libtraci backend (--traci, --gui) against
 * libsumo, and the life of the SUMO server btwsim starts.
 *
 *  - The same study through libsumo and libtraci gives the same frames:
 *    positions and speeds within 1e-9 m and 1e-9 m/s (TraCI carries IEEE
 *    doubles; the tolerance only allows for nothing), with 0.1 s substeps
 *    (positions off the whole metre) and lane changes, on the ring and on
 *    the open road (vehicles inserted by SUMO's flows).
 *  - A SUMO server that dies mid-run makes the next call fail with
 *    BTW_ESUMO naming how it ended (no hang, no SIGPIPE: SIGPIPE is ignored
 *    here as the program does).
 *  - btw_sumo_close leaves no server process behind.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "sumo_api.h"
#include "traffic.h"

static const char *jinyu_ring = BTW_SOURCE_DIR "/sumo_scenarios/jinyu/jinyu.sumocfg";
static const char *jinyu_open = BTW_SOURCE_DIR "/sumo_scenarios/jinyu_open/jinyu_open.sumocfg";

static void base_config(btw_traffic_config *tc, const char *sumocfg, int boundary) {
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
  tc->boundary = boundary;
  tc->rule.periodic = boundary == BTW_BOUNDARY_PERIODIC;
  tc->occupancy = 0.30;
  tc->warmup_steps = 0;
  tc->rule.p_change = 0.9;
}

/* Run both backends side by side, frame by frame. */
static void backends_agree(int boundary, int substeps, long steps) {
  btw_ctx ca, cb;
  btw_ctx_init(&ca);
  btw_ctx_init(&cb);
  ca.seed = cb.seed = 11;
  btw_traffic_config ta, tb;
  base_config(&ta, boundary == BTW_BOUNDARY_OPEN ? jinyu_open : jinyu_ring, boundary);
  base_config(&tb, boundary == BTW_BOUNDARY_OPEN ? jinyu_open : jinyu_ring, boundary);
  ta.substeps = tb.substeps = substeps;
  ta.steps = tb.steps = steps;
  tb.use_traci = 1;
  btw_traffic *a = NULL, *b = NULL;
  if (btw_traffic_create(&ca, &ta, &a)) fail_msg("libsumo: %s", ca.message);
  if (btw_traffic_create(&cb, &tb, &b)) fail_msg("libtraci: %s", cb.message);
  const btw_traffic_frame *fa, *fb;
  long frames = 0, fine = 0, changes = 0;
  size_t max_n = 0;
  int ra, rb;
  while ((ra = btw_traffic_step(&ca, a, &fa)) == 0) {
    rb = btw_traffic_step(&cb, b, &fb);
    if (rb) fail_msg("libtraci stopped at frame %ld: %s", frames, cb.message);
    assert_int_equal(fa->n, fb->n);
    assert_true(fa->t_s == fb->t_s);
    for (size_t i = 0; i < fa->n; i++) {
      assert_int_equal(fa->id[i], fb->id[i]);
      assert_int_equal(fa->lane[i], fb->lane[i]);
      if (fabs(fa->s_m[i] - fb->s_m[i]) > 1e-9 || fabs(fa->v_mps[i] - fb->v_mps[i]) > 1e-9)
        fail_msg("t=%g vehicle %d: libsumo %.12f m %.12f m/s, libtraci %.12f m %.12f m/s", fa->t_s,
                 fa->id[i], fa->s_m[i], fa->v_mps[i], fb->s_m[i], fb->v_mps[i]);
      fine += fabs(fa->s_m[i] * 100 - round(fa->s_m[i] * 100)) > 1e-6; /* beyond 0.01 m */
    }
    if (fa->n > max_n) max_n = fa->n;
    changes += btw_traffic_lane_changes(a, 0) + btw_traffic_lane_changes(a, 1);
    frames++;
  }
  assert_true(ra > 0);
  assert_true(btw_traffic_step(&cb, b, &fb) > 0);
  assert_true(frames >= steps * substeps);
  assert_true(changes > 0); /* moveTo went through both */
  if (substeps > 1) assert_true(fine > 1000); /* what 6-digit strings used to round */
  if (boundary == BTW_BOUNDARY_OPEN) assert_true(max_n > 20);
  btw_traffic_destroy(a);
  btw_traffic_destroy(b);
  btw_traffic_config_clear(&ta);
  btw_traffic_config_clear(&tb);
}

static void test_ring_substeps_identical(void **state) {
  (void)state;
  backends_agree(BTW_BOUNDARY_PERIODIC, 8, 60);
}

static void test_open_road_identical(void **state) {
  (void)state;
  backends_agree(BTW_BOUNDARY_OPEN, 1, 240);
}

/* Running, not a zombie. */
static int alive(long pid) {
  char path[64], buf[256];
  snprintf(path, sizeof path, "/proc/%ld/stat", pid);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  const char *close_paren = strrchr(buf, ')');
  return close_paren && close_paren[1] == ' ' && close_paren[2] != 'Z';
}

static btw_sumo *open_traci(btw_ctx *ctx) {
  btw_sumo_options so = {.sumocfg = jinyu_ring, .step_length_s = 1.0, .use_traci = 1};
  btw_sumo *s = NULL;
  if (btw_sumo_open(ctx, &so, &s)) fail_msg("%s", ctx->message);
  return s;
}

static void test_server_killed_mid_run(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_sumo *s = open_traci(&ctx);
  long pid = btw_sumo_server_pid(s);
  assert_true(pid > 0 && alive(pid));
  for (int k = 0; k < 3; k++) assert_int_equal(btw_sumo_step(&ctx, s), 0);
  assert_int_equal(kill((pid_t)pid, SIGKILL), 0);
  int rc = 0;
  for (int k = 0; k < 3 && !rc; k++) rc = btw_sumo_step(&ctx, s);
  assert_int_equal(rc, BTW_ESUMO);
  if (!strstr(ctx.message, "SUMO was killed by signal 9"))
    fail_msg("message '%s' does not say how SUMO ended", ctx.message);
  btw_sumo_close(s);
}

static void test_close_ends_server(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_sumo *s = open_traci(&ctx);
  long pid = btw_sumo_server_pid(s);
  assert_true(pid > 0);
  assert_int_equal(btw_sumo_step(&ctx, s), 0);
  btw_sumo_close(s);
  assert_false(alive(pid));
  /* and a failed start leaves none either */
  btw_sumo_options bad = {.sumocfg = BTW_SOURCE_DIR "/tests/data/traffic/missing.sumocfg",
                          .step_length_s = 1.0, .use_traci = 1};
  btw_sumo *t = NULL;
  assert_int_equal(btw_sumo_open(&ctx, &bad, &t), BTW_EINVAL); /* SUMO said "Error:": bad input */
  assert_null(t);
  if (!strstr(ctx.message, "SUMO exited with status 1"))
    fail_msg("message '%s' does not give SUMO's end", ctx.message);
}

int main(void) {
  signal(SIGPIPE, SIG_IGN); /* as src/app does */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ring_substeps_identical),
      cmocka_unit_test(test_open_road_identical),
      cmocka_unit_test(test_server_killed_mid_run),
      cmocka_unit_test(test_close_ends_server),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
