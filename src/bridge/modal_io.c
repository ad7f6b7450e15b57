/* modal_io.c — the btwsim modal file, version 1 (spec: docs/bridge.md).
 *
 *   # comment lines (the provenance header) anywhere before 'data'
 *   btwsim-modal 1
 *   nodes N
 *   modes M
 *   columns w v theta [dw] [dv] [dtheta]
 *   mode 1 <f_Hz> <damping> [type]       (M lines, numbered 1..M in order)
 *   data
 *   <x> <mode 1 columns> <mode 2 columns> …   (N lines, x increasing)
 *   end
 *
 * Every rule has its own message, "FILE:LINE: …", tested word for word in
 * tests/test_bridge_modal.c.  Values are written with 17 significant digits
 * so a write → read round trip is exact.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "bridge_impl.h"

/* The longest line of a modal file: a node row of 1 + modes x columns values
 * of up to 25 characters — 64 MiB holds 100 000 modes of 6 columns. */
#define MODAL_MAX_LINE ((size_t)64 << 20)

static const char *const col_names[6] = {"w", "v", "theta", "dw", "dv", "dtheta"};

int btw_modal_write(btw_ctx *ctx, const btw_modal *m, FILE *f) {
  fprintf(f, "btwsim-modal 1\n"
             "# axes: x along the deck from its start (m); y lateral, to the left; z up\n"
             "# w = z-displacement, v = y-displacement (m/sqrt(kg)); theta = rotation about x,\n"
             "# right-handed, a point at lateral offset e moves up by e*theta (rad/sqrt(kg));\n"
             "# dw, dv, dtheta = d/dx of those (per m).  Shapes are mass-normalised:\n"
             "# phi^T M phi = 1.  Frequencies in Hz, damping as a ratio of critical.\n");
  fprintf(f, "nodes %zu\nmodes %zu\ncolumns", m->n, m->m);
  for (int c = 0; c < 6; c++)
    if (m->col[c] >= 0) fprintf(f, " %s", col_names[c]);
  fprintf(f, "\n# mode  frequency_Hz  damping_ratio  type\n");
  for (size_t k = 0; k < m->m; k++)
    fprintf(f, "mode %zu %.17g %.17g %s\n", k + 1, m->freq_hz[k], m->zeta[k],
            btw_mode_type_name(m->type[k]));
  fprintf(f, "# x_m, then for each mode its columns\ndata\n");
  for (size_t j = 0; j < m->n; j++) {
    fprintf(f, "%.17g", m->x[j]);
    for (size_t k = 0; k < m->m; k++)
      for (size_t c = 0; c < m->nc; c++) fprintf(f, " %.17g", m->table[(j * m->nc + c) * m->m + k]);
    fputc('\n', f);
  }
  fprintf(f, "end\n");
  if (ferror(f)) return btw_fail(ctx, BTW_EIO, "writing the modal file failed");
  return 0;
}

static int eof_error(btw_lines *r, const char *expected) {
  if (btw_lines_error(r)) return btw_lines_error(r); /* not the end: a failed read */
  return btw_lines_fail(r, "unexpected end of file: expected %s", expected);
}

/* Text of the file, quoted for a message (escaped, at most BTW_QUOTE_MAX). */
#define Q(buf, text) btw_quote(buf, sizeof buf, text, BTW_QUOTE_MAX)

/* "key value" header line with a whole number >= lo. */
static int header_count(btw_lines *r, const char *key, long lo, size_t *out) {
  char *p = btw_lines_next(r);
  char want[64], q[64];
  snprintf(want, sizeof want, "'%s'", key);
  if (!p) return eof_error(r, want);
  size_t kl = strlen(key);
  if (strncmp(p, key, kl) || (p[kl] != ' ' && p[kl] != '\t'))
    return btw_lines_fail(r, "expected '%s N', found '%s'", key, Q(q, p));
  char *v = p + kl;
  while (*v == ' ' || *v == '\t') v++;
  char *end;
  errno = 0;
  long n = strtol(v, &end, 10);
  while (*end == ' ' || *end == '\t') end++;
  if (end == v || *end || errno || n < lo)
    return btw_lines_fail(r, "%s = '%s': expected a whole number >= %ld", key, Q(q, v), lo);
  *out = (size_t)n;
  return 0;
}

static char *token(char **p) {
  char *s = *p;
  while (*s == ' ' || *s == '\t' || *s == ',') s++;
  if (!*s) return *p = s, NULL;
  char *e = s;
  while (*e && *e != ' ' && *e != '\t' && *e != ',') e++;
  if (*e) *e++ = 0;
  *p = e;
  return s;
}

static int parse_double(const char *s, double *out) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end || errno == EINVAL) return -1;
  *out = v;
  return 0;
}

/* Grow *a (elements of `size` bytes) to hold at least `need`, doubling up
 * to `most`: storage follows the rows that arrive, never the header alone. */
static int grow(btw_ctx *ctx, void **a, size_t *cap, size_t need, size_t most, size_t size,
                const char *path) {
  if (need <= *cap) return 0;
  size_t nc = *cap ? *cap : 16;
  while (nc < need) nc = nc > most / 2 ? most : 2 * nc;
  if (nc < need) nc = need;
  void *b = btw_realloc(ctx, *a, nc * size);
  if (!b) return btw_fail(ctx, BTW_ENOMEM, "%s: out of memory", path);
  *a = b;
  *cap = nc;
  return 0;
}

int btw_modal_read(btw_ctx *ctx, const char *path, btw_modal **out) {
  *out = NULL;
  btw_lines r;
  int rc = btw_lines_open(ctx, &r, path, "modal file", BTW_LINES_BOM);
  if (rc) return rc;
  /* A node row holds 1 + modes x columns values: let it be long. */
  r.max_len = MODAL_MAX_LINE;
  size_t n = 0, M = 0, cap_rows = 0, cap_modes = 0;
  unsigned comps = 0;
  double *x = NULL, *table = NULL, *freq = NULL, *zeta = NULL;
  int *type = NULL;
  int have_type = 1;
  char q[64];
  char *p = btw_lines_next(&r);
  if (!p) {
    rc = eof_error(&r, "'btwsim-modal 1'");
    goto done;
  }
  {
    /* Not quoted: a path given by mistake may be any file (/etc/passwd). */
    char *q1 = p, *t1 = token(&q1), *t2 = token(&q1);
    if (!t1 || strcmp(t1, "btwsim-modal") || !t2) {
      rc = btw_lines_fail(&r, "not a btwsim modal file: expected 'btwsim-modal 1' as the first line");
      goto done;
    }
    if (strcmp(t2, "1") || token(&q1)) {
      rc = btw_lines_fail(&r,
                          "modal file version '%s' is not supported (this btwsim reads version 1)",
                          Q(q, t2));
      goto done;
    }
  }
  if ((rc = header_count(&r, "nodes", 2, &n)) || (rc = header_count(&r, "modes", 1, &M))) goto done;
  p = btw_lines_next(&r);
  if (!p) {
    rc = eof_error(&r, "'columns'");
    goto done;
  }
  {
    char *q1 = p, *t = token(&q1);
    if (!t || strcmp(t, "columns")) {
      rc = btw_lines_fail(&r, "expected 'columns w v theta ...', found '%s'", Q(q, p));
      goto done;
    }
    while ((t = token(&q1))) {
      int c = 0;
      while (c < 6 && strcmp(t, col_names[c])) c++;
      if (c == 6) {
        rc = btw_lines_fail(&r, "columns: unknown column '%s' (expected w v theta dw dv dtheta)",
                            Q(q, t));
        goto done;
      }
      if (comps & (1u << c)) {
        rc = btw_lines_fail(&r, "columns: '%s' appears twice", t);
        goto done;
      }
      if ((comps >> (c + 1)) != 0) {
        rc = btw_lines_fail(&r,
                            "columns: '%s' out of order (expected the order w v theta dw dv dtheta)",
                            t);
        goto done;
      }
      comps |= 1u << c;
    }
    if ((comps & BTW_COMP_WVT) != BTW_COMP_WVT) {
      rc = btw_lines_fail(&r, "columns: 'w', 'v' and 'theta' are required");
      goto done;
    }
  }
  size_t nc = 0;
  for (int c = 0; c < 6; c++) nc += (comps >> c) & 1u;
  /* Sizes against what a file can hold, in arithmetic that cannot wrap: a
   * value takes at least 2 bytes (a digit and a blank or line end), so a
   * node row needs 2·(1 + M·nc) − 1 bytes and the data 2·N·(1 + M·nc). */
  if (M > (r.max_len / 2 - 1) / nc) {
    rc = btw_lines_fail(&r,
                        "modes = %zu with %zu columns: a node row would hold more values than a "
                        "line of at most %zu bytes can: check the 'modes' line",
                        M, nc, r.max_len);
    goto done;
  }
  size_t per_row = 1 + M * nc; /* <= max_len / 2 */
  struct stat st;
  if (fstat(fileno(r.f), &st) == 0 && S_ISREG(st.st_mode) &&
      n > (size_t)st.st_size / 2 / per_row) {
    if (n > SIZE_MAX / 2 / per_row) snprintf(q, sizeof q, "more than 2^64");
    else snprintf(q, sizeof q, "at least %zu", 2 * n * per_row);
    rc = btw_lines_fail(&r,
                        "nodes = %zu, modes = %zu, %zu columns: the data would need %s "
                        "bytes, but the file has %lld: check the 'nodes' and 'modes' lines",
                        n, M, nc, q, (long long)st.st_size);
    goto done;
  }
  for (size_t k = 0; k < M; k++) {
    char want[64], num[32];
    snprintf(want, sizeof want, "'mode %zu'", k + 1);
    snprintf(num, sizeof num, "%zu", k + 1);
    p = btw_lines_next(&r);
    if (!p) {
      rc = eof_error(&r, want);
      goto done;
    }
    size_t cz = cap_modes, ct = cap_modes; /* the three grow together */
    if ((rc = grow(ctx, (void **)&freq, &cap_modes, k + 1, M, sizeof *freq, path)) ||
        (rc = grow(ctx, (void **)&zeta, &cz, cap_modes, cap_modes, sizeof *zeta, path)) ||
        (rc = grow(ctx, (void **)&type, &ct, cap_modes, cap_modes, sizeof *type, path)))
      goto done;
    char orig[64];
    Q(orig, p);
    char *q1 = p, *t = token(&q1), *id = token(&q1), *fs = token(&q1), *zs = token(&q1),
         *ts = token(&q1);
    if (!t || strcmp(t, "mode") || !id || strcmp(id, num)) {
      rc = btw_lines_fail(&r, "expected 'mode %s <frequency_Hz> <damping>', found '%s'", num, orig);
      goto done;
    }
    if (!fs || parse_double(fs, &freq[k]) || !isfinite(freq[k]) || freq[k] <= 0) {
      rc = btw_lines_fail(&r, "mode %s: frequency '%s' Hz: expected a finite number > 0", num,
                          Q(q, fs));
      goto done;
    }
    if (!zs || parse_double(zs, &zeta[k]) || !(zeta[k] >= 0 && zeta[k] < 1)) {
      rc = btw_lines_fail(&r, "mode %s: damping ratio '%s': expected a number in [0, 1)", num,
                          Q(q, zs));
      goto done;
    }
    if (ts) {
      int ty = 0;
      while (ty <= BTW_MODE_OTHER && strcmp(ts, btw_mode_type_name(ty))) ty++;
      if (ty > BTW_MODE_OTHER) {
        rc = btw_lines_fail(&r,
                            "mode %s: unknown type '%s' (expected vertical, lateral, torsional, "
                            "longitudinal or other)",
                            num, Q(q, ts));
        goto done;
      }
      type[k] = ty;
    } else {
      have_type = 0;
    }
    if (token(&q1)) {
      rc = btw_lines_fail(&r, "mode %s: unexpected text after the type", num);
      goto done;
    }
  }
  p = btw_lines_next(&r);
  if (!p || strcmp(p, "data")) {
    if (!p) rc = eof_error(&r, "'data'");
    else rc = btw_lines_fail(&r, "expected 'data' after the mode lines, found '%s'", Q(q, p));
    goto done;
  }
  for (size_t j = 0; j < n; j++) {
    p = btw_lines_next(&r);
    if (!p || !strcmp(p, "end")) {
      rc = btw_lines_error(&r);
      if (!rc) rc = btw_lines_fail(&r, "data: %zu node rows, expected %zu (nodes)", j, n);
      goto done;
    }
    size_t cr = cap_rows;
    if ((rc = grow(ctx, (void **)&x, &cap_rows, j + 1, n, sizeof *x, path)) ||
        (rc = grow(ctx, (void **)&table, &cr, cap_rows, cap_rows, (per_row - 1) * sizeof *table,
                   path)))
      goto done;
    char *q1 = p, *t;
    size_t cnt = 0;
    double *row = table + j * (per_row - 1);
    while ((t = token(&q1))) {
      double v;
      if (parse_double(t, &v) || !isfinite(v)) {
        rc = btw_lines_fail(&r, "node %zu: value '%s' is not a finite number", j + 1, Q(q, t));
        goto done;
      }
      if (cnt < per_row) {
        if (cnt == 0) x[j] = v;
        else row[((cnt - 1) % nc) * M + (cnt - 1) / nc] = v;
      }
      cnt++;
    }
    if (cnt != per_row) {
      rc = btw_lines_fail(&r, "node %zu: %zu values, expected %zu (x + modes x columns)", j + 1, cnt,
                          per_row);
      goto done;
    }
    if (j > 0 && !(x[j] > x[j - 1])) {
      rc = btw_lines_fail(&r,
                          "node %zu: x = %.9g m is not greater than the previous node's x = "
                          "%.9g m: x must increase strictly",
                          j + 1, x[j], x[j - 1]);
      goto done;
    }
  }
  p = btw_lines_next(&r);
  if (!p || strcmp(p, "end")) {
    if (!p) rc = eof_error(&r, "'end'");
    else
      rc = btw_lines_fail(&r, "data: more than %zu node rows, expected %zu (nodes)", n, n);
    goto done;
  }
  {
    btw_modal_spec sp = {.n_nodes = n, .n_modes = M, .comps = comps, .x = x, .table = table,
                         .freq_hz = freq, .damping = zeta, .type = have_type ? type : NULL,
                         .radius_m = 1.0};
    rc = btw_modal_create(ctx, &sp, path, out);
  }
done:
  btw_lines_close(&r);
  btw_free(x);
  btw_free(table);
  btw_free(freq);
  btw_free(zeta);
  btw_free(type);
  return rc;
}
