/* sumo_capture.c — what the program decides about SUMO's process state: the
 * capture of SUMO's text around an in-process load (sumo_api.h
 * btw_sumo_capture), and the TraCI timeout from the environment.
 *
 * libsumo prints its errors on stdout and stderr.  The descriptors are the
 * program's, so the program, not the library, redirects them: begin()
 * points descriptors 1 and 2 at a scratch file, end() puts them back and
 * hands the library the text, which it turns into the error message.  The
 * state is the process's (its descriptors): one capture at a time, as one
 * libsumo simulation per process.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"

static struct {
  int saved_out, saved_err;
  FILE *scratch;
} capture_state = {-1, -1, NULL};

static int capture_begin(void *ud) {
  (void)ud;
  if (capture_state.scratch) return -1; /* one at a time */
  FILE *f = tmpfile();
  if (!f) return -1;
  fflush(stdout), fflush(stderr);
  int out = dup(1), err = dup(2);
  if (out < 0 || err < 0 || dup2(fileno(f), 1) < 0 || dup2(fileno(f), 2) < 0) {
    if (out >= 0) dup2(out, 1), close(out);
    if (err >= 0) dup2(err, 2), close(err);
    fclose(f);
    return -1;
  }
  capture_state.saved_out = out, capture_state.saved_err = err, capture_state.scratch = f;
  return 0;
}

static void capture_end(void *ud, char *text, size_t size) {
  (void)ud;
  if (size) text[0] = '\0';
  FILE *f = capture_state.scratch;
  if (!f) return;
  fflush(stdout), fflush(stderr);
  dup2(capture_state.saved_out, 1), dup2(capture_state.saved_err, 2);
  close(capture_state.saved_out), close(capture_state.saved_err);
  capture_state.saved_out = capture_state.saved_err = -1;
  capture_state.scratch = NULL;
  rewind(f);
  size_t n = size ? fread(text, 1, size - 1, f) : 0;
  if (size) text[n] = '\0';
  fclose(f);
}

const btw_sumo_capture btw_app_sumo_capture = {.ud = NULL, .begin = capture_begin, .end = capture_end};

int btw_app_traci_timeout(btw_ctx *ctx, double *out) {
  *out = 0;
  const char *v = getenv("BTW_TRACI_TIMEOUT_S");
  if (!v || !*v) return 0;
  char *end = NULL;
  double s = strtod(v, &end);
  if (end == v || *end || !isfinite(s) || s < 0.1 || s > 1e6)
    return btw_fail(ctx, BTW_EINVAL, "BTW_TRACI_TIMEOUT_S = '%s': expected seconds in [0.1, 1e6]", v);
  *out = s;
  return 0;
}
