/* test_comfort_buffer.c — the record reader's buffer (src/comfort/record.c):
 * sized to the input, grown for long lines, capped at 2 BTW_COMFORT_LINE_MAX.
 *
 * Oracles: the allocator the context holds sees every request, so the
 * largest block the reader asks for is measured, not assumed (a small file
 * or a pipe of short lines needs no 2 MiB block; a long line gets a buffer
 * that holds it, at most 4 times its length — it doubles only when the
 * unread part of a line fills more than half of it — and never more than
 * the cap); the rows read are
 * the rows written (exact); a line of exactly BTW_COMFORT_LINE_MAX bytes
 * parses and one byte more gives the reader's line-too-long message, from a
 * file and from a pipe; a buffer that cannot grow is BTW_ENOMEM with a
 * message, and the reader still closes cleanly (LSan in the sanitizer
 * build).
 */
#define _DEFAULT_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmocka.h>

#include "comfort.h"

#define HEADER_SLACK 64 /* btw_malloc's block header (core.h: 32 bytes) and then some */

/* The default allocator, recording the largest request and refusing any
 * request above `refuse_above` (0: none). */
typedef struct spy {
  size_t largest, refuse_above;
} spy;

static void *spy_alloc(void *ud, void *ptr, size_t old_size, size_t new_size) {
  spy *s = ud;
  if (new_size > s->largest) s->largest = new_size;
  if (new_size && s->refuse_above && new_size > s->refuse_above) return NULL;
  return btw_alloc_default(NULL, ptr, old_size, new_size);
}

static void spy_ctx(btw_ctx *ctx, spy *s, size_t refuse_above) {
  btw_ctx_init(ctx);
  s->largest = 0;
  s->refuse_above = refuse_above;
  ctx->alloc = spy_alloc;
  ctx->alloc_ud = s;
}

/* The text of a record: row 0 "0,0,0,0", then for k = 1 .. rows-1 a row at
 * t = k ms; row `long_row` (0: none) is padded with blanks inside its
 * second field to exactly `long_len` bytes before its newline. */
static char *record(size_t rows, size_t long_row, size_t long_len, size_t *len) {
  size_t cap = rows * 40 + long_len + 64;
  char *text = malloc(cap);
  assert_non_null(text);
  size_t n = 0;
  for (size_t k = 0; k < rows; k++) {
    char row[64];
    int w = snprintf(row, sizeof row, "%g,%zu,2,3", (double)k * 1e-3, k);
    if (k == long_row && long_row) {
      const char *comma = strchr(row, ',');
      size_t head = (size_t)(comma + 1 - row), pad = long_len - (size_t)w;
      assert_true(long_len >= (size_t)w);
      memcpy(text + n, row, head);
      memset(text + n + head, ' ', pad);
      memcpy(text + n + head + pad, row + head, (size_t)w - head);
      n += long_len;
    } else {
      memcpy(text + n, row, (size_t)w);
      n += (size_t)w;
    }
    text[n++] = '\n';
  }
  text[n] = '\0';
  *len = n;
  return text;
}

static const char *write_file(const char *name, const char *text, size_t len) {
  FILE *f = fopen(name, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, len, f), len);
  fclose(f);
  return name;
}

/* A pipe a child writes `text` into in pieces of 1 to 9000 bytes; returns
 * its path (/dev/fd/N) and the child's pid in *pid. */
static const char *pipe_of(const char *text, size_t len, int *fd_out, pid_t *pid) {
  static char path[64];
  int fd[2];
  assert_int_equal(pipe(fd), 0);
  *pid = fork();
  assert_true(*pid >= 0);
  if (*pid == 0) {
    close(fd[0]);
    uint64_t s = 12345;
    for (size_t k = 0; k < len;) {
      s ^= s << 13, s ^= s >> 7, s ^= s << 17;
      size_t piece = 1 + s % 9000;
      if (piece > len - k) piece = len - k;
      ssize_t w = write(fd[1], text + k, piece);
      if (w <= 0) _exit(1);
      k += (size_t)w;
    }
    _exit(0);
  }
  close(fd[1]);
  *fd_out = fd[0];
  snprintf(path, sizeof path, "/dev/fd/%d", fd[0]);
  return path;
}

/* The writer ends, or dies of SIGPIPE when the reader stopped at an error. */
static void end_pipe(int fd, pid_t pid) {
  close(fd);
  int status;
  assert_int_equal(waitpid(pid, &status, 0), pid);
}

/* Read every row; check each against record()'s; 0 or the reader's error. */
static int read_rows(btw_ctx *ctx, const char *path, size_t *rows) {
  btw_comfort_reader *r = NULL;
  int rc = btw_comfort_reader_open(ctx, path, NULL, &r);
  if (rc) return rc;
  *rows = 0;
  double t[7], ax[7], ay[7], az[7];
  size_t n;
  while (!(rc = btw_comfort_reader_read(r, t, ax, ay, az, 7, &n)) && n)
    for (size_t j = 0; j < n; j++, ++*rows) {
      char want[32], got[32];
      snprintf(want, sizeof want, "%g", (double)*rows * 1e-3);
      snprintf(got, sizeof got, "%g", t[j]);
      assert_string_equal(got, want);
      assert_true(ax[j] == (double)*rows && ay[j] == 2.0 && az[j] == 3.0);
    }
  btw_comfort_reader_close(r);
  return rc;
}

/* A small file and a pipe of short lines: no block near 2 MiB. */
static void test_small_inputs_small_buffer(void **state) {
  (void)state;
  btw_ctx ctx;
  spy s;
  size_t len, rows;
  char *text = record(200, 0, 0, &len);
  const char *path = write_file("buffer_small.csv", text, len);
  spy_ctx(&ctx, &s, 0);
  assert_int_equal(read_rows(&ctx, path, &rows), 0);
  assert_int_equal(rows, 200);
  if (s.largest > len + 1 + HEADER_SLACK) fail_msg("a %zu-byte file: a %zu-byte block", len, s.largest);
  remove(path);
  free(text);

  text = record(20000, 0, 0, &len); /* > 64 KiB through the pipe */
  assert_true(len > (64 << 10));
  int fd;
  pid_t pid;
  path = pipe_of(text, len, &fd, &pid);
  spy_ctx(&ctx, &s, 0);
  assert_int_equal(read_rows(&ctx, path, &rows), 0);
  assert_int_equal(rows, 20000);
  if (s.largest > (64 << 10) + 1 + HEADER_SLACK)
    fail_msg("a pipe of short lines: a %zu-byte block", s.largest);
  end_pipe(fd, pid);
  free(text);
}

/* A line longer than the pipe's first buffer but within the limit parses;
 * the buffer grows to hold it, to at most 4 times the line. */
static void test_long_line_grows(void **state) {
  (void)state;
  const size_t long_len = 300000;
  btw_ctx ctx;
  spy s;
  size_t len, rows;
  char *text = record(50, 7, long_len, &len);
  int fd;
  pid_t pid;
  const char *path = pipe_of(text, len, &fd, &pid);
  spy_ctx(&ctx, &s, 0);
  assert_int_equal(read_rows(&ctx, path, &rows), 0);
  assert_int_equal(rows, 50);
  if (s.largest < long_len || s.largest > 4 * long_len + HEADER_SLACK)
    fail_msg("a %zu-byte line: the largest block is %zu bytes", long_len, s.largest);
  end_pipe(fd, pid);
  free(text);
}

/* Exactly BTW_COMFORT_LINE_MAX bytes parse; one more is the line-too-long
 * error, from a file and from a pipe; the buffer never exceeds the cap. */
static void test_limit_kept(void **state) {
  (void)state;
  const size_t cap = 2 * (size_t)BTW_COMFORT_LINE_MAX + 1 + HEADER_SLACK;
  char want[200];
  snprintf(want, sizeof want,
           "%%s:3: line longer than %d bytes: expected one sample per line", BTW_COMFORT_LINE_MAX);
  for (int over = 0; over <= 1; over++)
    for (int piped = 0; piped <= 1; piped++) {
      btw_ctx ctx;
      spy s;
      size_t len, rows = 0;
      char *text = record(5, 2, (size_t)BTW_COMFORT_LINE_MAX + (size_t)over, &len);
      int fd = -1;
      pid_t pid = 0;
      const char *path = piped ? pipe_of(text, len, &fd, &pid) : write_file("buffer_limit.csv", text, len);
      spy_ctx(&ctx, &s, 0);
      int rc = read_rows(&ctx, path, &rows);
      if (over) {
        char msg[300];
        snprintf(msg, sizeof msg, want, path);
        assert_int_equal(rc, BTW_EINVAL);
        assert_string_equal(ctx.message, msg);
      } else {
        if (rc) fail_msg("%s: %s", piped ? "pipe" : "file", ctx.message);
        assert_int_equal(rows, 5);
      }
      if (s.largest > cap) fail_msg("a %zu-byte block, above the cap", s.largest);
      if (piped) end_pipe(fd, pid);
      else remove(path);
      free(text);
    }
}

/* The buffer cannot grow: BTW_ENOMEM naming the file, after the rows before
 * the long line; closing frees everything. */
static void test_growth_out_of_memory(void **state) {
  (void)state;
  btw_ctx ctx;
  spy s;
  size_t len;
  char *text = record(50, 30, 300000, &len);
  int fd;
  pid_t pid;
  const char *path = pipe_of(text, len, &fd, &pid);
  spy_ctx(&ctx, &s, 100000);
  btw_comfort_reader *r = NULL;
  assert_int_equal(btw_comfort_reader_open(&ctx, path, NULL, &r), 0);
  double t[64], ax[64], ay[64], az[64];
  size_t n;
  assert_int_equal(btw_comfort_reader_read(r, t, ax, ay, az, 64, &n), BTW_ENOMEM);
  assert_int_equal(n, 30);
  char prefix[100];
  snprintf(prefix, sizeof prefix, "%s: out of memory for a line of more than ", path);
  if (strncmp(ctx.message, prefix, strlen(prefix))) fail_msg("message '%s'", ctx.message);
  assert_int_equal(btw_comfort_reader_read(r, t, ax, ay, az, 64, &n), BTW_ENOMEM);
  btw_comfort_reader_close(r);
  end_pipe(fd, pid);
  free(text);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_small_inputs_small_buffer),
      cmocka_unit_test(test_long_line_grows),
      cmocka_unit_test(test_limit_kept),
      cmocka_unit_test(test_growth_out_of_memory),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
