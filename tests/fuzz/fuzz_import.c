/* fuzz_import.c — the FE node, mode and frequency tables (src/bridge/import.c).
 *
 * Input: an options line, then the nodes, modes and frequency tables and
 * optionally a list of deck node ids, separated by lines "%%":
 *
 *   OPTS\n NODES \n%%\n MODES \n%%\n FREQS [\n%%\n DECK_IDS]
 *
 * OPTS characters: [0] '2' a 2-D model (else 3-D); [1] '0'/'1' shapes
 * declared not / mass-normalised (else not stated); [2] 's' rotations are
 * slopes; [3] 'm' the deck mass is known (1000 kg/m, 1e5 kg·m²/m);
 * [4..6] the FE axes feeding x, y, z (uppercase "X", lowercase "-X", any
 * other character as it is).  The deck line is y = z = 0 within 1e-3 m
 * unless deck ids are given.  A model that imports is evaluated along the
 * deck: its rows must be finite.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bridge.h"
#include "fuzz_util.h"

#define MAX_DECK 256

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const uint8_t *part[5];
  size_t len[5];
  size_t eol = 0;
  while (eol < size && data[eol] != '\n') eol++;
  const uint8_t *opt = data;
  size_t n_opt = eol;
  size_t start = eol < size ? eol + 1 : size;
  size_t n = fuzz_split(data + start, size - start, "\n%%\n", part, len, 5);
  btw_import_opts o;
  btw_import_defaults(&o);
  if (n_opt > 0 && opt[0] == '2') o.dimensions = 2;
  if (n_opt > 1) o.mass_normalised = opt[1] == '0' ? 0 : opt[1] == '1' ? 1 : -1;
  if (n_opt > 2) o.rotations_are_slopes = opt[2] == 's';
  if (n_opt > 3 && opt[3] == 'm') o.deck_mass = 1000, o.deck_mass_inertia = 1e5;
  char axis[3][3];
  for (int i = 0; i < 3; i++)
    if (n_opt > (size_t)(4 + i)) {
      char c = (char)opt[4 + i];
      if (c >= 'a' && c <= 'z') axis[i][0] = '-', axis[i][1] = (char)(c - 'a' + 'A'), axis[i][2] = 0;
      else axis[i][0] = c ? c : '?', axis[i][1] = 0;
      o.axis[i] = axis[i];
    }
  long deck[MAX_DECK];
  if (n > 3) {
    char *ids = malloc(len[3] + 1);
    if (!ids) abort();
    memcpy(ids, part[3], len[3]);
    ids[len[3]] = 0;
    char *p = ids, *end;
    while (o.n_deck < MAX_DECK) {
      long v = strtol(p, &end, 10);
      if (end == p) break;
      deck[o.n_deck++] = v;
      p = end;
    }
    free(ids);
    o.deck_nodes = deck;
  }
  o.nodes_file = fuzz_file("nodes.txt", part[0], len[0]);
  o.modes_file = fuzz_file("modes.txt", n > 1 ? part[1] : data, n > 1 ? len[1] : 0);
  o.freqs_file = fuzz_file("freqs.txt", n > 2 ? part[2] : data, n > 2 ? len[2] : 0);
  btw_ctx ctx;
  fuzz_ctx(&ctx);
  btw_modal *m = NULL;
  int rc = btw_modal_import(&ctx, &o, &m);
  fuzz_check(&ctx, rc, "btw_modal_import");
  if (rc) return 0;
  size_t nm = btw_modal_n_modes(m), nn = btw_modal_n_nodes(m);
  const double *x = btw_modal_x(m);
  double *w = malloc(nm * sizeof *w), *v = malloc(nm * sizeof *v), *t = malloc(nm * sizeof *t);
  if (!w || !v || !t) abort();
  for (size_t j = 0; j + 1 < nn; j++) {
    btw_modal_eval_wvt(m, 0.5 * (x[j] + x[j + 1]), w, v, t);
    for (size_t k = 0; k < nm; k++)
      if (!isfinite(w[k]) || !isfinite(v[k]) || !isfinite(t[k])) {
        fprintf(stderr, "fuzz: mode %zu between nodes %zu and %zu: not finite\n", k + 1, j + 1, j + 2);
        abort();
      }
  }
  free(w), free(v), free(t);
  btw_modal_destroy(m);
  return 0;
}
