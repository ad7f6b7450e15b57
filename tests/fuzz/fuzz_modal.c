/* fuzz_modal.c — the btwsim modal file (src/bridge/modal_io.c).
 *
 * Input: a modal file.  A file that reads is written back and read again:
 * the two must hold the same nodes, modes and values bit for bit (the
 * format's round-trip promise), and the rows at a few deck points (inside,
 * on the ends, outside, NaN) must be finite.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge.h"
#include "fuzz_util.h"

static void same(const btw_modal *a, const btw_modal *b) {
  size_t n = btw_modal_n_nodes(a), m = btw_modal_n_modes(a);
  if (n != btw_modal_n_nodes(b) || m != btw_modal_n_modes(b) || btw_modal_comps(a) != btw_modal_comps(b))
    abort();
  for (size_t j = 0; j < n; j++)
    if (btw_modal_x(a)[j] != btw_modal_x(b)[j]) abort();
  for (size_t k = 0; k < m; k++) {
    if (btw_modal_frequency_hz(a, k) != btw_modal_frequency_hz(b, k) ||
        btw_modal_damping(a)[k] != btw_modal_damping(b)[k] || btw_modal_type(a, k) != btw_modal_type(b, k))
      abort();
    for (size_t j = 0; j < n; j++)
      for (unsigned c = 0; c < 6; c++)
        if ((btw_modal_comps(a) >> c & 1u) && btw_modal_value(a, j, c, k) != btw_modal_value(b, j, c, k))
          abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  btw_ctx ctx;
  fuzz_ctx(&ctx);
  btw_modal *m = NULL, *back = NULL;
  int rc = btw_modal_read(&ctx, fuzz_file("bridge.modal", data, size), &m);
  fuzz_check(&ctx, rc, "btw_modal_read");
  if (rc) return 0;
  char path[700];
  snprintf(path, sizeof path, "%s/back.modal", fuzz_dir());
  FILE *f = fopen(path, "w");
  if (!f) abort();
  if (btw_modal_write(&ctx, m, f)) abort();
  fclose(f);
  if (btw_modal_read(&ctx, path, &back)) {
    fprintf(stderr, "fuzz: a written modal file does not read back: %s\n", ctx.message);
    abort();
  }
  same(m, back);
  size_t n = btw_modal_n_nodes(m), nm = btw_modal_n_modes(m);
  const double *x = btw_modal_x(m);
  double *w = malloc(nm * sizeof *w), *v = malloc(nm * sizeof *v), *dw = malloc(nm * sizeof *dw);
  if (!w || !v || !dw) abort();
  const double at[] = {x[0], x[n - 1], 0.5 * (x[0] + x[n - 1]), x[0] - 1, x[n - 1] + 1, NAN};
  for (size_t i = 0; i < sizeof at / sizeof *at; i++) {
    btw_modal_eval(m, at[i], 0.5, w, v, dw);
    for (size_t k = 0; k < nm; k++)
      if (!isfinite(w[k]) || !isfinite(v[k]) || !isfinite(dw[k])) {
        fprintf(stderr, "fuzz: mode %zu at x = %g: row not finite\n", k + 1, at[i]);
        abort();
      }
  }
  free(w), free(v), free(dw);
  btw_modal_destroy(back);
  btw_modal_destroy(m);
  return 0;
}
