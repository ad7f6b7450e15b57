/* test_io.c — the output folder: btwsim removes only what it can prove it
 * wrote (issue 9), a failed write stops at once and names its file, and a
 * folder that is not complete always says why (DIR.partial/FAILED).
 * Each test works in a fresh scratch folder (the current folder). */
#define _XOPEN_SOURCE 700
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io.h"

static const btw_provenance prov = {"test", "study.xml", "<btwsim/>", 7};

static char *home_before;

static int scratch_setup(void **state) {
  char tmpl[] = "/tmp/btw_test_io_XXXXXX";
  char *dir = mkdtemp(tmpl);
  if (!dir) return -1;
  *state = strdup(dir);
  home_before = getenv("HOME") ? strdup(getenv("HOME")) : NULL;
  return chdir(dir);
}

static int scratch_teardown(void **state) {
  char cmd[256];
  if (chdir("/tmp") != 0) return -1;
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", (char *)*state);
  int rc = system(cmd);
  free(*state);
  if (home_before) setenv("HOME", home_before, 1);
  free(home_before);
  return rc;
}

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

static int exists(const char *path) {
  struct stat st;
  return lstat(path, &st) == 0;
}

static char *slurp(const char *path) {
  static char buf[4096];
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

/* A complete run into `dir` with one data file. */
static int run(btw_ctx *ctx, const char *dir) {
  btw_outdir *od = NULL;
  int rc = btw_outdir_open(ctx, dir, &prov, 0, &od);
  if (rc) return rc;
  FILE *f = btw_outdir_file(ctx, od, "data.csv");
  assert_non_null(f);
  fprintf(f, "a,b\n1,2\n");
  return btw_outdir_commit(ctx, od);
}

static void test_commit_writes_manifest_and_replaces_own_folder(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  assert_int_equal(run(&ctx, "out"), 0);
  assert_true(exists("out/data.csv") && exists("out/PROVENANCE") && exists("out/MANIFEST"));
  assert_false(exists("out/FAILED"));
  assert_false(exists("out.partial"));
  const char *m = slurp("out/MANIFEST");
  assert_non_null(strstr(m, "\nPROVENANCE\n"));
  assert_non_null(strstr(m, "\ndata.csv\n"));
  assert_int_equal(run(&ctx, "out/"), 0); /* its own folder is replaced; '/' ignored */
  assert_true(exists("out/data.csv"));
  assert_false(exists("out.partial"));
}

/* The case: `-o .` with a user's CSV, notes and a PROVENANCE. */
static void test_current_folder_never_replaced(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  write_file("input.csv", "t,ax\n");
  write_file("notes.txt", "mine\n");
  write_file("PROVENANCE", "# btwsim 0.1.0\n");
  assert_int_equal(run(&ctx, "."), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "'.'"));
  assert_int_equal(run(&ctx, ".."), BTW_EINVAL);
  assert_int_equal(run(&ctx, "/"), BTW_EINVAL);
  assert_true(exists("input.csv") && exists("notes.txt") && exists("PROVENANCE"));
  assert_false(exists("..partial") || exists("...partial"));
  /* the current folder named by its full path, and a folder above it */
  char *cwd = realpath(".", NULL);
  assert_int_equal(run(&ctx, cwd), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "current folder"));
  *strrchr(cwd, '/') = '\0';
  assert_int_equal(run(&ctx, cwd), BTW_EINVAL);
  free(cwd);
  assert_true(exists("input.csv") && exists("notes.txt"));
}

/* Even a genuine btwsim folder is not replaced while it is the current one. */
static void test_own_folder_not_replaced_from_inside(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  assert_int_equal(run(&ctx, "out"), 0);
  assert_int_equal(chdir("out"), 0);
  assert_int_equal(run(&ctx, "../out"), BTW_EINVAL);
  assert_int_equal(chdir(".."), 0);
  assert_true(exists("out/data.csv"));
  /* nor the home folder */
  char *cwd = realpath("out", NULL);
  setenv("HOME", cwd, 1);
  assert_int_equal(run(&ctx, "out"), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "home folder"));
  free(cwd);
  assert_true(exists("out/data.csv"));
}

static void test_foreign_folders_refused(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  /* a folder holding a PROVENANCE but no btwsim MANIFEST */
  assert_int_equal(mkdir("mine", 0777), 0);
  write_file("mine/PROVENANCE", "# btwsim\n");
  write_file("mine/data.txt", "keep\n");
  assert_int_equal(run(&ctx, "mine"), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "not a btwsim output"));
  assert_true(exists("mine/data.txt"));
  assert_false(exists("mine.partial"));
  /* a forged MANIFEST that lists a path outside the folder */
  write_file("mine/MANIFEST", "# btwsim output folder v1: btwsim wrote the files listed below and "
                              "removes only these\n../victim\ndata.txt\n");
  assert_int_equal(run(&ctx, "mine"), BTW_EINVAL);
  assert_true(exists("mine/data.txt"));
  /* an empty folder the user made is not btwsim's either */
  assert_int_equal(mkdir("empty", 0777), 0);
  assert_int_equal(run(&ctx, "empty"), BTW_EINVAL);
  assert_true(exists("empty"));
  /* a plain file */
  write_file("file", "x\n");
  assert_int_equal(run(&ctx, "file"), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "not a folder"));
}

/* A btwsim folder to which the user added a file is no longer replaced. */
static void test_own_folder_with_user_file_refused(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  assert_int_equal(run(&ctx, "out"), 0);
  write_file("out/my_notes.txt", "keep\n");
  assert_int_equal(run(&ctx, "out"), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "'my_notes.txt'"));
  assert_true(exists("out/my_notes.txt") && exists("out/data.csv"));
  assert_false(exists("out.partial"));
  /* a subfolder, even with a listed name */
  unlink("out/my_notes.txt");
  unlink("out/data.csv");
  assert_int_equal(mkdir("out/data.csv", 0777), 0);
  assert_int_equal(run(&ctx, "out"), BTW_EINVAL);
  assert_true(exists("out/data.csv"));
}

static void test_partial_folder_only_when_ours(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  /* the case: mine.partial/sub/data.txt */
  assert_int_equal(mkdir("mine.partial", 0777), 0);
  assert_int_equal(mkdir("mine.partial/sub", 0777), 0);
  write_file("mine.partial/sub/data.txt", "keep\n");
  assert_int_equal(run(&ctx, "mine"), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "mine.partial"));
  assert_true(exists("mine.partial/sub/data.txt"));
  assert_false(exists("mine"));
  /* a failed btwsim run's partial folder is replaced by the next run */
  btw_outdir *od = NULL;
  assert_int_equal(btw_outdir_open(&ctx, "out", &prov, 0, &od), 0);
  btw_outdir_abort(od, "boom");
  assert_string_equal(slurp("out.partial/FAILED"), "boom\n");
  assert_int_equal(run(&ctx, "out"), 0);
  assert_false(exists("out.partial"));
  assert_true(exists("out/data.csv"));
}

/* A second run into the same folder while the first writes it: refused, the
 * first run's files untouched (its MANIFEST is locked). */
static void test_running_partial_not_taken(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_outdir *first = NULL, *second = NULL;
  assert_int_equal(btw_outdir_open(&ctx, "out", &prov, 0, &first), 0);
  FILE *f = btw_outdir_file(&ctx, first, "data.csv");
  assert_non_null(f);
  assert_int_equal(btw_outdir_open(&ctx, "out", &prov, 0, &second), BTW_EINVAL);
  assert_null(second);
  assert_non_null(strstr(ctx.message, "being written by another btwsim run"));
  assert_true(exists("out.partial/data.csv"));
  fprintf(f, "1\n");
  btw_clear_error(&ctx);
  assert_int_equal(btw_outdir_commit(&ctx, first), 0);
  assert_true(exists("out/data.csv"));
  assert_int_equal(run(&ctx, "out"), 0); /* once it is done, the folder is replaced as usual */
}

static void test_names_refused(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  assert_int_equal(run(&ctx, ""), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "empty"));
  assert_false(exists(".partial"));
  assert_int_equal(run(&ctx, "no/such/out"), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "parent folder 'no/such' does not exist"));
  assert_false(exists("no"));
  write_file("plain", "x\n");
  assert_int_equal(run(&ctx, "plain/out"), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "'plain' is not a folder"));
}

static void test_symlinks_refused(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  assert_int_equal(run(&ctx, "real"), 0); /* a genuine btwsim folder behind the link */
  assert_int_equal(symlink("real", "link"), 0);
  assert_int_equal(run(&ctx, "link"), BTW_EINVAL);
  assert_non_null(strstr(ctx.message, "symbolic link"));
  assert_true(exists("real/data.csv"));
  assert_false(exists("link.partial"));
  assert_int_equal(symlink("real", "other.partial"), 0);
  assert_int_equal(run(&ctx, "other"), BTW_EINVAL);
  assert_true(exists("real/data.csv") && exists("other.partial"));
}

/* While a run works, FAILED says it has not finished (a killed run leaves
 * that); abort replaces it by the reason; commit removes it. */
static void test_failed_marker_from_the_start(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_outdir *od = NULL;
  assert_int_equal(btw_outdir_open(&ctx, "out", &prov, 0, &od), 0);
  const char *t = slurp("out.partial/FAILED");
  assert_non_null(t);
  assert_non_null(strstr(t, "has not finished"));
  char *p = btw_outdir_path_of(&ctx, od, "own.csv");
  assert_non_null(p);
  write_file(p, "written by another writer\n");
  btw_free(p);
  assert_null(btw_outdir_path_of(&ctx, od, "../escape"));
  assert_int_equal(ctx.status, BTW_EINTERNAL);
  btw_clear_error(&ctx);
  assert_int_equal(btw_outdir_commit(&ctx, od), 0);
  assert_false(exists("out/FAILED"));
  assert_non_null(strstr(slurp("out/MANIFEST"), "\nown.csv\n"));
  assert_int_equal(run(&ctx, "out"), 0); /* own.csv was listed: replaced */
  assert_false(exists("out/own.csv"));
}

/* A full disk: writes to data.csv go to /dev/full.  The check names that
 * file at once; the commit names the same one and leaves FAILED, no DIR. */
static void test_failed_write_named_at_once(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  btw_outdir *od = NULL;
  assert_int_equal(btw_outdir_open(&ctx, "out", &prov, 0, &od), 0);
  FILE *ok = btw_outdir_file(&ctx, od, "ok.csv");
  FILE *f = btw_outdir_file(&ctx, od, "data.csv");
  assert_non_null(ok);
  assert_non_null(f);
  assert_int_equal(btw_outdir_check(&ctx, od), 0);
  int full = open("/dev/full", O_WRONLY);
  assert_true(full >= 0);
  assert_true(dup2(full, fileno(f)) >= 0);
  close(full);
  fprintf(ok, "fine\n");
  fprintf(f, "1,2\n");
  assert_int_equal(btw_outdir_check(&ctx, od), BTW_EIO);
  assert_non_null(strstr(ctx.message, "writing 'out.partial/data.csv' failed: "));
  assert_non_null(strstr(ctx.message, strerror(ENOSPC)));
  btw_clear_error(&ctx);
  assert_int_equal(btw_outdir_commit(&ctx, od), BTW_EIO);
  assert_non_null(strstr(ctx.message, "writing 'out.partial/data.csv' failed: "));
  assert_false(exists("out"));
  const char *t = slurp("out.partial/FAILED");
  assert_non_null(t);
  assert_non_null(strstr(t, "data.csv"));
  /* and the next run replaces that partial folder */
  assert_int_equal(run(&ctx, "out"), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_commit_writes_manifest_and_replaces_own_folder,
                                      scratch_setup, scratch_teardown),
      cmocka_unit_test_setup_teardown(test_current_folder_never_replaced, scratch_setup,
                                      scratch_teardown),
      cmocka_unit_test_setup_teardown(test_own_folder_not_replaced_from_inside, scratch_setup,
                                      scratch_teardown),
      cmocka_unit_test_setup_teardown(test_foreign_folders_refused, scratch_setup, scratch_teardown),
      cmocka_unit_test_setup_teardown(test_own_folder_with_user_file_refused, scratch_setup,
                                      scratch_teardown),
      cmocka_unit_test_setup_teardown(test_partial_folder_only_when_ours, scratch_setup,
                                      scratch_teardown),
      cmocka_unit_test_setup_teardown(test_running_partial_not_taken, scratch_setup,
                                      scratch_teardown),
      cmocka_unit_test_setup_teardown(test_names_refused, scratch_setup, scratch_teardown),
      cmocka_unit_test_setup_teardown(test_symlinks_refused, scratch_setup, scratch_teardown),
      cmocka_unit_test_setup_teardown(test_failed_marker_from_the_start, scratch_setup,
                                      scratch_teardown),
      cmocka_unit_test_setup_teardown(test_failed_write_named_at_once, scratch_setup,
                                      scratch_teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
