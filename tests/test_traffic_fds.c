/* test_traffic_fds.c — the library leaves the process's descriptors 1 and 2
 * alone (issue 11: "the library does not ... redirect file descriptors 1
 * and 2"); capturing SUMO's text is the program's choice, through the
 * btw_sumo_capture hook (sumo_api.h).
 *
 *  - No hook: an in-process SUMO start that SUMO refuses (an option it does
 *    not know) prints SUMO's "Error:" line on the process's own stderr: the
 *    test points descriptor 2 at a file first and finds the line there;
 *    descriptors 1 and 2 refer to the same files before and after, and
 *    after a successful start of the short ring through btw_traffic_create.
 *  - A hook: it is called once around the load, begin before end, and the
 *    text it gives back joins the message (as btwsim's own capture does;
 *    tests/cli/errors.tsv `traffic-sumo-option` checks the program's).
 */
#define _POSIX_C_SOURCE 200809L
#include <fcntl.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "sumo_api.h"
#include "traffic.h"

static char bad_cfg[64];

/* A .sumocfg of the short ring with an option SUMO does not know. */
static void write_bad_cfg(void) {
  snprintf(bad_cfg, sizeof bad_cfg, "/tmp/btw_fds_XXXXXX");
  int fd = mkstemp(bad_cfg);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  assert_non_null(f);
  fprintf(f,
          "<configuration>\n  <input>\n    <net-file value=\"%s/sumo_scenarios/short_ring/short_ring.net.xml\"/>\n"
          "    <additional-files value=\"%s/vtypes/classes.xml\"/>\n  </input>\n"
          "  <processing>\n    <no-such-option value=\"1\"/>\n  </processing>\n</configuration>\n",
          BTW_SOURCE_DIR, BTW_SOURCE_DIR);
  fclose(f);
}

static void same_file(int fd, const struct stat *before) {
  struct stat now;
  assert_int_equal(fstat(fd, &now), 0);
  if (now.st_dev != before->st_dev || now.st_ino != before->st_ino)
    fail_msg("descriptor %d now refers to another file", fd);
}

static void test_no_hook_leaves_fds(void **state) {
  (void)state;
  write_bad_cfg();
  /* descriptor 2 on a file of the test's (the test is the program here) */
  char err_path[] = "/tmp/btw_fds_err_XXXXXX";
  int ef = mkstemp(err_path);
  assert_true(ef >= 0);
  fflush(stderr);
  int saved_err = dup(2);
  assert_true(saved_err >= 0);
  assert_true(dup2(ef, 2) >= 0);
  struct stat out0, err0;
  assert_int_equal(fstat(1, &out0), 0);
  assert_int_equal(fstat(2, &err0), 0);

  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_sumo_options bad = {.sumocfg = bad_cfg, .step_length_s = 1.0};
  btw_sumo *s = NULL;
  int rc = btw_sumo_open(&ctx, &bad, &s);
  same_file(1, &out0);
  same_file(2, &err0);
  /* a successful start through the traffic API, no hook either */
  btw_traffic_config tc;
  btw_traffic_config_defaults(&tc);
  tc.sumocfg = btw_strdup(NULL, BTW_SOURCE_DIR "/sumo_scenarios/short_ring/short_ring.sumocfg");
  static const char *edges[] = {"approach_in", "bridge", "approach_out"};
  tc.n_route_edges = 3;
  tc.route_edges = btw_calloc(NULL, 3, sizeof *tc.route_edges);
  for (int i = 0; i < 3; i++) tc.route_edges[i] = btw_strdup(NULL, edges[i]);
  tc.n_classes = 1;
  tc.class_vtype[0] = btw_strdup(NULL, "sedan");
  tc.class_share[0] = 1;
  tc.steps = 5;
  tc.warmup_steps = 0;
  btw_ctx c2;
  btw_ctx_init(&c2);
  btw_traffic *t = NULL;
  int rc2 = btw_traffic_create(&c2, &tc, &t);
  same_file(1, &out0);
  same_file(2, &err0);
  btw_traffic_destroy(t);
  btw_traffic_config_clear(&tc);

  fflush(stderr);
  assert_true(dup2(saved_err, 2) >= 0);
  close(saved_err);
  if (rc2) fail_msg("short ring: %s", c2.message);
  /* without the text the library cannot tell SUMO refused the user's files
   * (its "Error:" went to stderr): a SUMO failure (sumo_api.h) */
  assert_int_equal(rc, BTW_ESUMO);
  assert_null(s);
  printf("message: %s\n", ctx.message);
  /* SUMO's own line reached the process's stderr, not a scratch file */
  char text[8192] = "";
  FILE *f = fdopen(ef, "r");
  assert_non_null(f);
  rewind(f);
  size_t n = fread(text, 1, sizeof text - 1, f);
  text[n] = '\0';
  fclose(f);
  unlink(err_path);
  printf("stderr during the start: %s\n", text);
  if (!strstr(text, "Error: No option with the name 'no-such-option' exists."))
    fail_msg("SUMO's error did not reach descriptor 2: '%s'", text);
  unlink(bad_cfg);
}

/* ---- a hook ---------------------------------------------------------------- */
typedef struct {
  int begun, ended;
} calls;

static int hook_begin(void *ud) {
  calls *c = ud;
  assert_int_equal(c->ended, 0);
  c->begun++;
  return 0;
}

static void hook_end(void *ud, char *text, size_t size) {
  calls *c = ud;
  assert_int_equal(c->begun, 1);
  c->ended++;
  snprintf(text, size, "Loading...\nError: what the hook kept\n");
}

static void test_hook_text_joins_message(void **state) {
  (void)state;
  write_bad_cfg();
  calls c = {0, 0};
  btw_sumo_capture cap = {.ud = &c, .begin = hook_begin, .end = hook_end};
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_sumo_options bad = {.sumocfg = bad_cfg, .step_length_s = 1.0, .capture = &cap};
  btw_sumo *s = NULL;
  assert_int_equal(btw_sumo_open(&ctx, &bad, &s), BTW_EINVAL);
  unlink(bad_cfg);
  printf("message: %s\n", ctx.message);
  assert_int_equal(c.begun, 1);
  assert_int_equal(c.ended, 1);
  /* the "Error:" lines of what was kept, on one line */
  assert_non_null(strstr(ctx.message, "(Error: what the hook kept)"));
  assert_null(strstr(ctx.message, "Loading"));
}

int main(void) {
  if (!getenv("SUMO_HOME")) setenv("SUMO_HOME", BTW_SUMO_HOME_DEFAULT, 1); /* as btwsim's main() */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_no_hook_leaves_fds),
      cmocka_unit_test(test_hook_text_joins_message),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
