/* cmd_modes.c — `btwsim modes BRIDGE.xml [-o DIR]`: generate or import the
 * modes of a bridge description (root <bridge>, or a study: its <bridge>
 * section, or the default bridge when it has none) and write
 *   DIR/bridge.modal   the modal file (docs/bridge.md), read back by runs;
 *   DIR/modes.csv      mode, frequency, period, damping, type;
 *   DIR/deck.csv       the deck geometry: edge, start, length, lane offsets;
 *   with --tables, for a generated model, also the FE node, mode and
 *   frequency tables of every node (fe_nodes.csv, fe_modes.csv,
 *   fe_frequencies.csv) in the format <import> reads;
 *   with --at x1,x2,… or --at-file FILE, DIR/modes_at.csv: w, v, θ and
 *   their x-derivatives of every mode at those deck points (interpolated as
 *   a run interpolates them);
 * and print the frequency table with the first vertical, lateral and
 * torsional modes on stdout.  Bad points (not numbers, off the mode shapes)
 * are refused before the output folder is made.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "bridge.h"
#include "io.h"

static void print_table(FILE *f, const btw_bridge *b, int csv) {
  const btw_modal *m = b->modal;
  size_t n = btw_modal_n_modes(m);
  if (csv) fprintf(f, "mode,frequency_Hz,period_s,damping_ratio,type\n");
  else fprintf(f, "%5s %12s %10s %8s  %s\n", "mode", "f [Hz]", "T [s]", "zeta", "type");
  for (size_t k = 0; k < n; k++) {
    double fz = btw_modal_frequency_hz(m, k);
    const char *t = btw_mode_type_name(btw_modal_type(m, k));
    if (csv)
      fprintf(f, "%zu,%.10g,%.10g,%.6g,%s\n", k + 1, fz, 1 / fz, btw_modal_damping(m)[k], t);
    else
      fprintf(f, "%5zu %12.5f %10.4f %8.4f  %s\n", k + 1, fz, 1 / fz, btw_modal_damping(m)[k], t);
  }
}

/* Deck points for --at ("1,2.5,3") and --at-file (numbers separated by
 * blanks or commas, '#' comments), appended to *pts. */
typedef struct points {
  double *x;
  size_t n, cap;
} points;

static int add_numbers(btw_ctx *ctx, points *p, char *text, const char *where) {
  char *save = NULL, q[64];
  for (char *t = strtok_r(text, " \t,;", &save); t; t = strtok_r(NULL, " \t,;", &save)) {
    char *end;
    errno = 0;
    double v = strtod(t, &end);
    if (end == t || *end || !isfinite(v))
      return btw_fail(ctx, BTW_EINVAL, "%s: '%s' is not a finite number (a deck x in m)", where,
                      btw_quote(q, sizeof q, t, BTW_QUOTE_MAX));
    if (p->n == p->cap) {
      size_t nc = p->cap ? 2 * p->cap : 64;
      double *g = btw_realloc(ctx, p->x, nc * sizeof *g);
      if (!g) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
      p->x = g, p->cap = nc;
    }
    p->x[p->n++] = v;
  }
  return 0;
}

static int read_points(btw_ctx *ctx, const char *at, const char *at_file, points *p) {
  int rc = 0;
  if (at) {
    char *copy = btw_strdup(ctx, at), where[96], q[64];
    if (!copy) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
    snprintf(where, sizeof where, "--at '%s'", btw_quote(q, sizeof q, at, BTW_QUOTE_MAX));
    rc = add_numbers(ctx, p, copy, where);
    btw_free(copy);
    if (rc) return rc;
  }
  if (at_file) {
    btw_lines in;
    if ((rc = btw_lines_open(ctx, &in, at_file, "the --at-file points", BTW_LINES_BOM))) return rc;
    char *line, where[BTW_MSG_MAX / 2];
    while (!rc && (line = btw_lines_next(&in))) {
      snprintf(where, sizeof where, "%.*s:%ld", (int)sizeof where - 24, at_file, in.lineno);
      rc = add_numbers(ctx, p, line, where);
    }
    if (!rc) rc = btw_lines_error(&in);
    btw_lines_close(&in);
    if (rc) return rc;
  }
  if ((at || at_file) && p->n == 0)
    return btw_fail(ctx, BTW_EINVAL, "%s: no deck point given", at ? "--at" : at_file);
  return 0;
}

/* Every point on the mode shapes, or the first that is not. */
static int check_points(btw_ctx *ctx, const btw_bridge *b, const points *p) {
  const double *x = btw_modal_x(b->modal);
  size_t n = btw_modal_n_nodes(b->modal);
  for (size_t i = 0; i < p->n; i++)
    if (!(p->x[i] >= x[0] && p->x[i] <= x[n - 1]))
      return btw_fail(ctx, BTW_EINVAL,
                      "deck point %zu: x = %g m is off the mode shapes, which cover x = %g to %g m "
                      "(x along the deck from its start)",
                      i + 1, p->x[i], x[0], x[n - 1]);
  return 0;
}

static int write_points(btw_ctx *ctx, const btw_bridge *b, const points *p, FILE *f) {
  const btw_modal *m = b->modal;
  size_t M = btw_modal_n_modes(m);
  double *r = btw_malloc(ctx, 6 * (M ? M : 1) * sizeof *r);
  if (!r) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
  static const unsigned comp[3] = {BTW_COMP_W, BTW_COMP_V, BTW_COMP_T};
  fprintf(f,
          "# modes of '%s' at deck points: x along the deck from its start (m); w up, v to the\n"
          "# left (m/sqrt(kg)); theta about x, right-handed (rad/sqrt(kg)); d*_dx their\n"
          "# x-derivatives (per m); mass-normalised shapes, interpolated as a run does\n"
          "x_m,mode,frequency_Hz,w,v,theta,dw_dx,dv_dx,dtheta_dx\n",
          b->name);
  for (size_t i = 0; i < p->n; i++) {
    for (int c = 0; c < 6; c++) btw_modal_eval_comp(m, p->x[i], comp[c % 3], c / 3, r + c * M);
    for (size_t k = 0; k < M; k++) {
      fprintf(f, "%.17g,%zu,%.10g", p->x[i], k + 1, btw_modal_frequency_hz(m, k));
      for (int c = 0; c < 6; c++) fprintf(f, ",%.17g", r[c * M + k]);
      fputc('\n', f);
    }
  }
  btw_free(r);
  if (ferror(f)) return btw_fail(ctx, BTW_EIO, "writing modes_at.csv failed");
  return 0;
}

/* Solve the generated FE model again and write its full tables. */
static int write_tables(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *root,
                        btw_outdir *od) {
  btw_fe *fe = NULL;
  btw_fe_modes *modes = NULL;
  int method = 0;
  size_t nm = 0;
  char *pn = NULL, *pm = NULL, *pf = NULL;
  int rc = btw_bridge_fe_from_config(ctx, cfg, root, &fe, &method, &nm);
  if (rc) {
    btw_fail_prefix(ctx, "--tables: ");
    return rc;
  }
  size_t neq = btw_fe_n_equations(fe);
  if (nm > neq) nm = neq;
  if (!(rc = btw_fe_solve(ctx, fe, nm, method, &modes))) {
    pn = btw_outdir_path_of(ctx, od, "fe_nodes.csv");
    pm = btw_outdir_path_of(ctx, od, "fe_modes.csv");
    pf = btw_outdir_path_of(ctx, od, "fe_frequencies.csv");
    rc = pn && pm && pf ? btw_fe_export_tables(ctx, fe, modes, pn, pm, pf)
                        : (ctx->status ? ctx->status : BTW_ENOMEM);
  }
  btw_free(pn), btw_free(pm), btw_free(pf);
  btw_fe_modes_destroy(modes);
  btw_fe_destroy(fe);
  return rc;
}

int btw_cmd_modes(int argc, char **argv) {
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_cli cli = {.command = "modes",
                 .usage = "BRIDGE.xml",
                 .summary = "Generate (FE) or import the modes of a bridge description and write "
                            "the modal file,\nthe frequency table and the deck geometry. BRIDGE.xml "
                            "is a <bridge> file\n(configs/bridges/*.xml) or a study with a <bridge> "
                            "section."};
  int tables = 0;
  const char *at = NULL, *at_file = NULL;
  points pts = {0};
  const btw_cli_opt extra[] = {
      {"--tables", NULL, &tables,
       "also write the FE node/mode/frequency tables (generated models; the <import> format)"},
      {"--at", &at, NULL, "X1,X2,... deck points (m): w, v, theta and slopes to modes_at.csv"},
      {"--at-file", &at_file, NULL, "FILE of deck points (m, blank/comma separated, # comments)"},
      {NULL, NULL, NULL, NULL}};
  int rc = btw_cli_parse(&ctx, argc, argv, &cli, extra);
  if (rc || cli.help) {
    btw_cli_free(&cli);
    return rc;
  }
  btw_config *cfg = NULL;
  btw_bridge *b = NULL;
  btw_outdir *od = NULL;
  char *dir = NULL, *dump = NULL;
  if ((rc = read_points(&ctx, at, at_file, &pts))) goto done;
  if ((rc = btw_app_load_study(&ctx, &cli, &cfg))) goto done;
  const btw_cfg_node *root = btw_config_root(cfg);
  if (!strcmp(btw_cfg_name(root), "btwsim")) root = btw_cfg_child(root, "bridge");
  if (!root) { /* a study without a bridge section: the default bridge */
    btw_info(&ctx, "bridge: %s has no <bridge> section: using the default bridge", cli.input);
    if (tables) {
      rc = btw_fail(&ctx, BTW_EINVAL, "--tables: %s has no <bridge> section", cli.input);
      goto done;
    }
    if ((rc = btw_bridge_load_default(&ctx, &b))) goto done;
  } else if ((rc = btw_bridge_from_config(&ctx, cfg, root, &b))) {
    goto done;
  }
  if (pts.n && (rc = check_points(&ctx, b, &pts))) goto done;
  dir = btw_app_output_dir(&ctx, &cli);
  dump = btw_config_dump(&ctx, cfg);
  btw_provenance prov = {.command = "modes", .study_file = cli.input, .config_text = dump,
                         .seed = ctx.seed};
  if (!dir || !dump || (rc = btw_outdir_open(&ctx, dir, &prov, cli.force ? BTW_OUTDIR_FORCE : 0, &od))) {
    if (!rc) rc = ctx.status ? ctx.status : BTW_ENOMEM;
    goto done;
  }
  FILE *fm = btw_outdir_file(&ctx, od, "bridge.modal");
  FILE *ft = btw_outdir_file(&ctx, od, "modes.csv");
  FILE *fd = btw_outdir_file(&ctx, od, "deck.csv");
  if (!fm || !ft || !fd) {
    rc = ctx.status ? ctx.status : BTW_EIO;
    goto done;
  }
  if ((rc = btw_modal_write(&ctx, b->modal, fm))) goto done;
  print_table(ft, b, 1);
  fprintf(fd, "# deck of '%s' on SUMO edge '%s': starts at %g m along the edge, %g m long\n"
              "# lane offsets: lane centre line y from the shear centre, + to the left\n"
              "lane,offset_m,width_m\n",
          b->name, b->deck.edge, b->deck.start_m, b->deck.length_m);
  for (size_t i = 0; i < b->deck.n_lanes; i++)
    fprintf(fd, "%zu,%g,%g\n", i, b->deck.lane_offset_m[i], b->deck.lane_width_m);
  if (tables && (rc = write_tables(&ctx, cfg, root, od))) goto done;
  if (pts.n) {
    FILE *fa = btw_outdir_file(&ctx, od, "modes_at.csv");
    if (!fa) {
      rc = ctx.status ? ctx.status : BTW_EIO;
      goto done;
    }
    if ((rc = write_points(&ctx, b, &pts, fa))) goto done;
  }
  if ((rc = btw_outdir_commit(&ctx, od))) {
    od = NULL;
    goto done;
  }
  od = NULL;
  if (ctx.verbosity > BTW_QUIET) {
    printf("%s: %zu modes at %zu deck nodes, deck %g m on edge '%s'\n", b->name,
           btw_modal_n_modes(b->modal), btw_modal_n_nodes(b->modal), b->deck.length_m,
           b->deck.edge);
    print_table(stdout, b, 0);
    for (int t = BTW_MODE_VERTICAL; t <= BTW_MODE_TORSIONAL; t++)
      for (size_t k = 0; k < btw_modal_n_modes(b->modal); k++)
        if (btw_modal_type(b->modal, k) == t) {
          printf("first %-9s mode: %zu, %.4f Hz\n", btw_mode_type_name(t), k + 1,
                 btw_modal_frequency_hz(b->modal, k));
          break;
        }
    printf("written to %s\n", dir);
  }
done:
  if (od) btw_outdir_abort(od, ctx.message);
  btw_bridge_destroy(b);
  btw_config_destroy(cfg);
  btw_free(dir);
  btw_free(dump);
  btw_free(pts.x);
  btw_cli_free(&cli);
  return btw_app_report(&ctx, "modes");
}
