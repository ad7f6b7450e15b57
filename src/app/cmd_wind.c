/* cmd_wind.c — `btwsim wind STUDY.xml`: the turbulent wind field alone (for
 * buffeting studies and to inspect the field), from the study's <wind> over
 * its bridge (the default bridge when it has none), written to
 *   DIR/wind.csv     u and w histories at the output points (m/s), over the
 *                    field's duration;
 *   DIR/points.csv   every field point: one-period sample variance and the
 *                    discrete target (equal to 1e-6; windowed fields: target);
 *   DIR/spectra.csv  target one-sided spectra and the coherence at one dx;
 *   DIR/modal.csv    steady + buffeting modal wind forces of the first modes;
 * and a summary on stdout.  `tools/plot_wind.py DIR` plots the histories and
 * their spectra against the targets.  A <traffic> section sets the run's
 * length: the field must not be shorter (exit 2).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "bridge.h"
#include "io.h"
#include "wind.h"

#define MAX_OUT 32

typedef struct wind_job {
  btw_ctx *ctx;
  btw_config *cfg;
  const btw_cfg_node *wn;
  btw_bridge *bridge;
  btw_wind_params p;
  btw_deck_section sec;
  btw_wind *wind;
  double xs[MAX_OUT];
  size_t n_out;
  long every, n_modes;
  double gen_s;
} wind_job;

static int read_job(wind_job *j) {
  btw_ctx *ctx = j->ctx;
  const btw_cfg_node *root = btw_config_root(j->cfg);
  int rc;
  if (strcmp(btw_cfg_name(root), "btwsim"))
    return btw_fail(ctx, BTW_EINVAL, "%s: expected a study (root <btwsim>), found <%s>", btw_config_file(j->cfg),
                    btw_cfg_name(root));
  j->wn = btw_cfg_child(root, "wind");
  const btw_cfg_node *bn = btw_cfg_child(root, "bridge");
  if (bn) rc = btw_bridge_from_config(ctx, j->cfg, bn, &j->bridge);
  else rc = btw_bridge_load_default(ctx, &j->bridge);
  if (rc) return rc;
  if ((rc = btw_wind_params_from_config(ctx, j->cfg, j->wn, j->bridge->deck.length_m, &j->p))) return rc;
  /* the run's length: <traffic steps> rule steps of 1 s */
  const btw_cfg_node *tn = btw_cfg_child(root, "traffic");
  double run_s = 0;
  if (tn) {
    long steps = 3600;
    if ((rc = btw_cfg_long(ctx, j->cfg, tn, "steps", 3600, 1, 100000000, &steps))) return rc;
    run_s = (double)steps;
  }
  if (!j->wn || !btw_cfg_has(j->wn, "duration")) {
    if (run_s > 0) j->p.duration_s = run_s;
  } else if (run_s > j->p.duration_s) {
    return btw_cfg_fail(ctx, j->cfg, j->wn, "attribute 'duration' = '%g': the wind field is shorter than the run "
                                            "(%g s of <traffic steps>): expected at least %g s",
                        j->p.duration_s, run_s, run_s);
  }
  if ((rc = btw_wind_section_for_bridge(ctx, j->cfg, j->bridge, &j->sec))) return rc;
  const btw_cfg_node *on = j->wn ? btw_cfg_child(j->wn, "output") : NULL;
  j->every = 1, j->n_modes = 6;
  if ((rc = btw_cfg_long(ctx, j->cfg, on, "every", 1, 1, 1000000, &j->every)) ||
      (rc = btw_cfg_long(ctx, j->cfg, on, "modes", 6, 0, 10000, &j->n_modes)))
    return rc;
  const char *raw = NULL;
  if ((rc = btw_cfg_string(ctx, j->cfg, on, "points", NULL, &raw))) return rc;
  if (raw) {
    for (const char *s = raw; *s;) {
      while (*s == ' ' || *s == ',') s++;
      if (!*s) break;
      char *end;
      double x = strtod(s, &end);
      if (end == s || j->n_out >= MAX_OUT || x < j->p.x_from_m - 1e-9 || x > j->p.x_to_m + 1e-9)
        return btw_cfg_fail(ctx, j->cfg, on, "attribute 'points' = '%s': expected at most %d positions in the "
                                             "field's extent %g .. %g m", raw, MAX_OUT, j->p.x_from_m, j->p.x_to_m);
      j->xs[j->n_out++] = x;
      s = end;
    }
  } else {
    for (int i = 0; i < 5; i++) j->xs[j->n_out++] = j->p.x_from_m + 0.25 * i * (j->p.x_to_m - j->p.x_from_m);
  }
  return 0;
}

static int write_outputs(wind_job *j, btw_outdir *od) {
  btw_ctx *ctx = j->ctx;
  btw_wind_field *f = btw_wind_get_field_mut(j->wind);
  const btw_wind_params *p = btw_wind_field_params(f);
  FILE *fw = btw_outdir_file(ctx, od, "wind.csv"), *fp = btw_outdir_file(ctx, od, "points.csv");
  FILE *fs = btw_outdir_file(ctx, od, "spectra.csv");
  if (!fw || !fp || !fs) return ctx->status ? ctx->status : BTW_EIO;
  double su = btw_wind_sigma(p, 0), sw = btw_wind_sigma(p, 1), dt = btw_wind_field_dt(f);
  fprintf(fw, "# wind: U_ms=%g direction_deg=%g z_m=%g z0_m=%g sigma_u_ms=%g sigma_w_ms=%g spectrum_u=%s "
              "spectrum_w=%s decay_u=%g decay_w=%g points=%zu dx_m=%g period_s=%g dt_s=%g fmax_hz=%g\n",
          p->U, p->beta_deg, p->z_m, p->z0_m, su, sw, btw_wind_spectrum_name(p->comp[0].spectrum),
          btw_wind_spectrum_name(p->comp[1].spectrum), p->comp[0].decay, p->comp[1].decay,
          btw_wind_field_n_points(f), btw_wind_field_dx(f), btw_wind_field_period(f), dt, p->f_max_hz);
  fprintf(fw, "# columns: time, then the along-wind gust u and the vertical gust w (up +) at each deck x\nt_s");
  for (size_t i = 0; i < j->n_out; i++) fprintf(fw, ",u_x%g_ms", j->xs[i]);
  for (size_t i = 0; i < j->n_out; i++) fprintf(fw, ",w_x%g_ms", j->xs[i]);
  fprintf(fw, "\n");
  long ns = lround(p->duration_s / dt);
  int rc;
  for (long s = 0; s < ns; s += j->every) {
    double t = (double)s * dt;
    if ((s % 4096) == 0 && (rc = btw_wind_field_prepare(ctx, f, t, fmin(t + 4096 * dt, p->duration_s)))) return rc;
    double u[MAX_OUT], w[MAX_OUT];
    for (size_t i = 0; i < j->n_out; i++) btw_wind_field_eval(f, j->xs[i], t, &u[i], &w[i]);
    fprintf(fw, "%.4f", t);
    for (size_t i = 0; i < j->n_out; i++) fprintf(fw, ",%.5f", u[i]);
    for (size_t i = 0; i < j->n_out; i++) fprintf(fw, ",%.5f", w[i]);
    fprintf(fw, "\n");
  }
  fprintf(fp, "# one-period sample variance of every field point and its discrete target (m2/s2)\n"
              "point,x_m,var_u_sample,var_u_target,var_w_sample,var_w_target\n");
  for (size_t k = 0; k < btw_wind_field_n_points(f); k++) {
    double v[2] = {NAN, NAN};
    for (int c = 0; c < 2 && !btw_wind_field_windowed(f); c++) {
      size_t n;
      const float *s = btw_wind_field_series(f, c, k, NULL, &n);
      double m = 0, q = 0;
      for (size_t i = 0; i < n; i++) m += s[i];
      m /= (double)n;
      for (size_t i = 0; i < n; i++) q += (s[i] - m) * (s[i] - m);
      v[c] = q / (double)n;
    }
    fprintf(fp, "%zu,%.4f,%.10g,%.10g,%.10g,%.10g\n", k, btw_wind_field_x(f, k), v[0],
            btw_wind_field_target_variance(f, 0, k), v[1], btw_wind_field_target_variance(f, 1, k));
  }
  fprintf(fs, "# target one-sided spectra (m2/s2 per Hz) and Davenport coherence at dx = %g m\n"
              "f_Hz,S_u,S_w,coh_u,coh_w\n", btw_wind_field_dx(f));
  for (double fr = 1e-3; fr <= p->f_max_hz * 1.0001; fr *= pow(10, 0.02))
    fprintf(fs, "%.6g,%.6g,%.6g,%.6g,%.6g\n", fr, btw_wind_psd(p, 0, fr), btw_wind_psd(p, 1, fr),
            btw_wind_coherence(p, 0, fr, btw_wind_field_dx(f)), btw_wind_coherence(p, 1, fr, btw_wind_field_dx(f)));
  btw_wind_deck *d = btw_wind_get_deck(j->wind);
  size_t nm = d ? btw_wind_deck_n_modes(d) : 0;
  if (nm > (size_t)j->n_modes) nm = (size_t)j->n_modes;
  if (d && nm > 0) {
    FILE *fm = btw_outdir_file(ctx, od, "modal.csv");
    if (!fm) return ctx->status ? ctx->status : BTW_EIO;
    size_t all = btw_wind_deck_n_modes(d);
    double *fv = btw_calloc(ctx, all, sizeof *fv);
    if (!fv) return btw_fail(ctx, BTW_ENOMEM, "out of memory");
    fprintf(fm, "# steady + buffeting modal wind forces (N*sqrt(kg)/kg = modal force of mass-normalised modes)\nt_s");
    for (size_t k = 0; k < nm; k++)
      fprintf(fm, ",mode%zu_%.4gHz", k + 1, btw_modal_frequency_hz(j->bridge->modal, k));
    fprintf(fm, "\n");
    for (long s = 0; s < ns; s += j->every) {
      double t = (double)s * dt;
      memset(fv, 0, all * sizeof *fv);
      btw_wind_deck_steady(d, fv);
      btw_wind_deck_buffeting(d, t, fv);
      fprintf(fm, "%.4f", t);
      for (size_t k = 0; k < nm; k++) fprintf(fm, ",%.6g", fv[k]);
      fprintf(fm, "\n");
    }
    btw_free(fv);
  }
  return 0;
}

int btw_cmd_wind(int argc, char **argv) {
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_cli cli = {.command = "wind", .usage = "STUDY.xml",
                 .summary = "Generate the turbulent wind field of a study (its <wind> over its bridge) alone:\n"
                            "histories at output points (wind.csv), variances per point (points.csv), target\n"
                            "spectra (spectra.csv), modal wind forces (modal.csv)."};
  int rc = btw_cli_parse(&ctx, argc, argv, &cli, NULL);
  if (rc || cli.help) {
    btw_cli_free(&cli);
    return rc;
  }
  wind_job j = {.ctx = &ctx};
  btw_outdir *od = NULL;
  char *dir = NULL, *dump = NULL;
  if ((rc = btw_app_load_study(&ctx, &cli, &j.cfg)) || (rc = read_job(&j))) goto done;
  double t0 = btw_now_s();
  if ((rc = btw_wind_create(&ctx, &j.p, &j.sec, j.bridge, NULL, NULL, NULL, 0, &j.wind))) goto done;
  j.gen_s = btw_now_s() - t0;
  if (!(dir = btw_app_output_dir(&ctx, &cli))) {
    rc = ctx.status ? ctx.status : BTW_ENOMEM;
    goto done;
  }
  dump = btw_config_dump(&ctx, j.cfg);
  btw_provenance prov = {.command = "wind", .study_file = cli.input, .config_text = dump, .seed = ctx.seed};
  if ((rc = dump ? btw_outdir_open(&ctx, dir, &prov, cli.force ? BTW_OUTDIR_FORCE : 0, &od) : ctx.status)) goto done;
  if ((rc = write_outputs(&j, od))) goto done;
  rc = btw_outdir_commit(&ctx, od);
  od = NULL;
  if (rc) goto done;
  if (ctx.verbosity > BTW_QUIET) {
    const btw_wind_field *f = btw_wind_get_field(j.wind);
    printf("wind: U = %g m/s from %g deg over '%s'; sigma_u = %.3f, sigma_w = %.3f m/s (%s, %s)\n", j.p.U,
           j.p.beta_deg, j.bridge->name, btw_wind_sigma(&j.p, 0), btw_wind_sigma(&j.p, 1),
           btw_wind_spectrum_name(j.p.comp[0].spectrum), btw_wind_spectrum_name(j.p.comp[1].spectrum));
    printf("field: %zu points x = %g .. %g m (dx %.3f m), %g s at %g Hz (period %g s), %.1f MB%s; generated with "
           "the deck loads in %.2f s\n", btw_wind_field_n_points(f), j.p.x_from_m, j.p.x_to_m, btw_wind_field_dx(f),
           j.p.duration_s, 1 / j.p.dt_s, btw_wind_field_period(f), btw_wind_field_bytes(f) / 1e6,
           btw_wind_field_windowed(f) ? " (windowed)" : "", j.gen_s);
    printf("written to %s\n", dir);
  }
done:
  if (od) btw_outdir_abort(od, ctx.message);
  btw_wind_destroy(j.wind);
  btw_bridge_destroy(j.bridge);
  btw_config_destroy(j.cfg);
  btw_free(dir), btw_free(dump);
  btw_cli_free(&cli);
  return btw_app_report(&ctx, "wind");
}
