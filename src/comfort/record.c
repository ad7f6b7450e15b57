/* record.c — the reader of acceleration records (t, ax, ay, az text files).
 *
 * Invariants: the file is read once, front to back, with read(2) into one
 * buffer, so a pipe works; a line is parsed where it lies in the buffer (no
 * copy, no getline); `line` counts every physical line, skipped ones too, so
 * a message names the line an editor shows; the first error is kept and
 * returned again.
 *
 * The buffer: a regular file's size plus one byte (so the first refill also
 * sees the end of the file), anything else (a pipe) BUF_START, never more
 * than BUF_MAX = 2 BTW_COMFORT_LINE_MAX.  After a refill has moved the
 * unparsed tail to the front, the buffer doubles (up to BUF_MAX) when the
 * tail fills more than half of it, so a read always has room for at least
 * half a buffer and a partial line (at most BTW_COMFORT_LINE_MAX) always
 * fits beside more data.  So the buffer grows only for a line longer than
 * half of it (or a file that grows while it is read), at most
 * log2(BUF_MAX / start) times per reader (5 from BUF_START), never with the
 * number of lines; memory is bounded by BUF_MAX whatever the file's length.
 * Why not always BUF_MAX: a 2 MiB block per record costs its page faults on
 * every record read (under ASan, which maps such blocks afresh each time,
 * 10 ms a record).
 *
 * Numbers: a field is a number if strtod() reads all of it; the value is the
 * one strtod() gives, bit for bit (the correctly rounded one).  Two exact
 * paths do the common cases without strtod, w being the integer of the
 * digits and e the decimal exponent:
 *  - w <= 2^53, |e| <= 22: w and 10^|e| are exact doubles and one IEEE
 *    division or multiplication rounds correctly (Clinger, "How to read
 *    floating point numbers accurately", PLDI 1990);
 *  - w < 2^64 (up to 19 digits, as %.17g or numpy's %.18e write), |e| <= 27,
 *    where long double has a 64-bit significand: w and 10^|e| are exact
 *    there, one operation gives q = the value rounded to 64 bits, and
 *    rounding q to double gives the correctly rounded value unless q is
 *    exactly halfway between two doubles (the low 11 of its 64 bits are
 *    0x400) — then, and within one unit of it, strtod decides.  A runtime
 *    check turns this path off where long double arithmetic is not 64-bit
 *    (x87 precision control at 53 bits, valgrind).
 * Both need round-to-nearest and no excess precision in double arithmetic
 * (FLT_EVAL_METHOD 0, as on x86-64 SSE2); otherwise every number goes to
 * strtod.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "comfort_impl.h"

#define MAX_FIELDS 256
#define BUF_MAX ((size_t)2 * BTW_COMFORT_LINE_MAX)
#define BUF_START ((size_t)64 << 10)

/* ---- numbers ------------------------------------------------------------ */
static const double POW10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                 1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

#if LDBL_MANT_DIG == 64
#define LONG_PATH 1
static const long double POW10L[28] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,
    1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
    1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L}; /* 5^27 < 2^64: all exact */
#else
#define LONG_PATH 0
#endif

/* 1 when long double arithmetic really rounds to 64 bits here. */
static int long_path_works(void) {
#if LONG_PATH
  volatile long double big = 9223372036854775808.0L, one = 1.0L; /* 2^63 */
  volatile long double sum = big + one;
  return sum - big == one;
#else
  return 0;
#endif
}

/* 1 and *out when [s, e) is a plain decimal an exact path can do; 0 when
 * strtod must decide (other syntax, too many digits, big exponent, a tie).
 * ld: the 64-bit long double path may be used. */
static inline int fast_number(const char *s, const char *e, int ld, double *out) {
#if FLT_EVAL_METHOD != 0
  (void)s, (void)e, (void)ld, (void)out;
  return 0;
#else
  const char *p = s;
  int neg = 0, any = 0, nd = 0, dexp = 0;
  uint64_t w = 0;
  if (p < e && (*p == '-' || *p == '+')) neg = *p++ == '-';
  while (p < e && *p == '0') p++, any = 1;
  for (; p < e && (unsigned)(*p - '0') < 10u; p++, any = 1) {
    if (++nd > 19) return 0;
    w = 10 * w + (uint64_t)(*p - '0');
  }
  if (p < e && *p == '.') {
    p++;
    if (w == 0)
      while (p < e && *p == '0') p++, dexp--, any = 1;
    for (; p < e && (unsigned)(*p - '0') < 10u; p++, any = 1) {
      if (++nd > 19) return 0;
      w = 10 * w + (uint64_t)(*p - '0');
      dexp--;
    }
  }
  if (!any) return 0;
  if (p < e && (*p == 'e' || *p == 'E')) {
    p++;
    int eneg = 0, x = 0;
    if (p < e && (*p == '-' || *p == '+')) eneg = *p++ == '-';
    if (p == e || (unsigned)(*p - '0') >= 10u) return 0;
    for (; p < e && (unsigned)(*p - '0') < 10u; p++)
      if (x < 100000) x = 10 * x + (*p - '0');
    dexp += eneg ? -x : x;
  }
  if (p != e) return 0;
  double v;
  if (w == 0) v = 0.0;
  else if (w <= (UINT64_C(1) << 53) && dexp >= -22 && dexp <= 22) {
    v = (double)w;
    if (dexp < 0) v /= POW10[-dexp];
    else v *= POW10[dexp];
  } else {
#if LONG_PATH
    if (!ld || dexp < -27 || dexp > 27) return 0;
    long double q = (long double)w;
    if (dexp < 0) q /= POW10L[-dexp];
    else q *= POW10L[dexp];
    uint64_t bits; /* the 64-bit significand */
#if defined(__x86_64__) || defined(__i386__)
    memcpy(&bits, &q, sizeof bits); /* x87 extended: the significand is the low 8 bytes */
#else
    int ex;
    bits = (uint64_t)ldexpl(frexpl(q, &ex), 64);
#endif
    unsigned low = (unsigned)(bits & 0x7FF);
    if (low >= 0x3FF && low <= 0x401) return 0; /* at (or next to) a double midpoint */
    v = (double)q;
#else
    (void)ld;
    return 0;
#endif
  }
  *out = neg ? -v : v;
  return 1;
#endif
}

/* strtod on [s, e): the byte at e is set to NUL for the call and restored
 * (the buffer always has one byte to spare after the data). */
static int slow_number(char *s, char *e, double *out) {
  if (s == e) return -1;
  char keep = *e, *end;
  *e = '\0';
  errno = 0;
  double v = strtod(s, &end);
  *e = keep;
  if (end != e) return -1;
  *out = v;
  return 0;
}

static inline int number(char *s, char *e, int ld, double *out) {
  return fast_number(s, e, ld, out) ? 0 : slow_number(s, e, out);
}

int btw_comfort_parse_number(const char *s, const char *end, double *out) {
  if (fast_number(s, end, long_path_works(), out)) return 0;
  size_t n = (size_t)(end - s);
  char *tmp = btw_malloc(NULL, n + 1); /* a test hook, without a context */
  if (!tmp) return -1;
  memcpy(tmp, s, n);
  int rc = slow_number(tmp, tmp + n, out);
  btw_free(tmp);
  return rc;
}

/* ---- the reader ----------------------------------------------------------- */
struct btw_comfort_reader {
  btw_ctx *ctx;
  char *path; /* copy, for messages */
  int fd;
  char *buf;       /* cap + 1 bytes (one to spare after the data) */
  size_t cap;      /* BUF_START .. BUF_MAX, or a regular file's size + 1 */
  char *cur, *end; /* unparsed bytes */
  int eof;
  int status;      /* first error, returned again */
  long line;
  int header_done, had_header, nfields, defaults;
  int ld; /* long_path_works() */
  int col[4];                 /* field index of t, ax, ay, az */
  signed char want[MAX_FIELDS]; /* field -> 0..3, or -1 */
  char names[4][64];
  btw_comfort_record_info info;
  double prev_t;
};

/* Up to 40 characters of [s, e) in quotes, non-printable bytes as \xHH. */
static const char *quoted(const char *s, const char *e, char *buf, size_t size) {
  size_t k = 0;
  buf[k++] = '\'';
  for (const char *p = s; p < e && k + 8 < size; p++) {
    if (p - s >= 40) {
      memcpy(buf + k, "...", 3);
      k += 3;
      break;
    }
    unsigned char c = (unsigned char)*p;
    if (c >= 0x20 && c < 0x7f) buf[k++] = (char)c;
    else k += (size_t)snprintf(buf + k, size - k, "\\x%02X", c);
  }
  buf[k++] = '\'';
  buf[k] = '\0';
  return buf;
}

static int rfail(btw_comfort_reader *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int rfail(btw_comfort_reader *r, const char *fmt, ...) {
  char msg[BTW_MSG_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  r->status = btw_fail(r->ctx, BTW_EINVAL, "%s:%ld: %s", r->path, r->line, msg);
  return r->status;
}

int btw_comfort_reader_open(btw_ctx *ctx, const char *path, const char *const names[4],
                            btw_comfort_reader **out) {
  static const char *const defaults[4] = {"t", "ax", "ay", "az"};
  *out = NULL;
  btw_comfort_reader *r = btw_calloc(ctx, 1, sizeof *r);
  if (!r) return BTW_ENOMEM;
  r->ctx = ctx;
  r->fd = -1;
  r->defaults = 1;
  for (int k = 0; k < 4; k++) {
    const char *n = names && names[k] ? names[k] : defaults[k];
    snprintf(r->names[k], sizeof r->names[k], "%s", n);
    if (strcmp(n, defaults[k])) r->defaults = 0;
  }
  r->path = btw_strdup_printf(ctx, "%s", path);
  if (!r->path) {
    btw_comfort_reader_close(r);
    return BTW_ENOMEM;
  }
  r->info.dt_min = INFINITY;
  r->ld = long_path_works();
  r->fd = open(path, O_RDONLY | O_CLOEXEC);
  if (r->fd < 0) {
    int rc = btw_fail(ctx, BTW_EINVAL, "cannot open '%s': %s", path, strerror(errno));
    btw_comfort_reader_close(r);
    return rc;
  }
  struct stat st;
  r->cap = BUF_START;
  if (fstat(r->fd, &st) == 0 && S_ISREG(st.st_mode))
    r->cap = (uintmax_t)st.st_size < BUF_MAX ? (size_t)st.st_size + 1 : BUF_MAX;
  if (!(r->buf = btw_calloc(ctx, 1, r->cap + 1))) {
    btw_comfort_reader_close(r);
    return BTW_ENOMEM;
  }
  r->cur = r->end = r->buf;
#ifdef POSIX_FADV_SEQUENTIAL
  (void)posix_fadvise(r->fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
  *out = r;
  return 0;
}

void btw_comfort_reader_close(btw_comfort_reader *r) {
  if (!r) return;
  if (r->fd >= 0) close(r->fd);
  btw_free(r->buf);
  btw_free(r->path);
  btw_free(r);
}

void btw_comfort_reader_info(const btw_comfort_reader *r, btw_comfort_record_info *info) {
  *info = r->info;
  info->line = r->line;
}

/* Move the unparsed tail to the front, make room (the header says when the
 * buffer grows) and read more: 0, or an error. */
static int refill(btw_comfort_reader *r) {
  size_t left = (size_t)(r->end - r->cur);
  if (r->cur != r->buf) memmove(r->buf, r->cur, left);
  if (left > r->cap / 2 && r->cap < BUF_MAX) {
    size_t cap = r->cap < BUF_MAX / 2 ? 2 * r->cap : BUF_MAX;
    char *buf = btw_realloc(r->ctx, r->buf, cap + 1);
    if (!buf) {
      r->status = btw_fail(r->ctx, BTW_ENOMEM, "%s: out of memory for a line of more than %zu bytes",
                           r->path, left);
      return r->status;
    }
    r->buf = buf;
    r->cap = cap;
  }
  r->cur = r->buf;
  r->end = r->buf + left;
  while (!r->eof && (size_t)(r->end - r->buf) < r->cap) {
    ssize_t got = read(r->fd, r->end, r->cap - (size_t)(r->end - r->buf));
    if (got < 0) {
      if (errno == EINTR) continue;
      r->status = btw_fail(r->ctx, BTW_EIO, "%s: read error: %s", r->path, strerror(errno));
      return r->status;
    }
    if (got == 0) r->eof = 1;
    r->end += got;
    if (memchr(r->end - got, '\n', (size_t)got)) break; /* a whole line: go parse */
  }
  return 0;
}

static int name_matches(const char *field, const char *name) {
  size_t n = strlen(name);
  for (size_t i = 0; i < n; i++)
    if (tolower((unsigned char)field[i]) != tolower((unsigned char)name[i])) return 0;
  char c = field[n];
  return c == '\0' || c == '_' || c == ' ' || c == '[' || c == '(';
}

typedef struct span {
  char *s, *e;
} span;

/* Split [p, le) into fields: on ',' ';' and tabs when the line has ',' or
 * ';', else on runs of blanks; each trimmed of blanks and quotes.  Returns
 * the number of fields (fields beyond max are counted, not stored). */
static int split(char *p, char *le, int delimited, span *f, int max) {
  int n = 0;
  for (;;) {
    if (!delimited) {
      while (p < le && (*p == ' ' || *p == '\t')) p++;
      if (p == le) break;
    }
    char *s = p;
    if (delimited)
      while (p < le && *p != ',' && *p != ';' && *p != '\t') p++;
    else
      while (p < le && *p != ' ' && *p != '\t') p++;
    char *e = p;
    while (s < e && (*s == ' ' || *s == '"')) s++;
    while (e > s && (e[-1] == ' ' || e[-1] == '"')) e--;
    if (n < max) f[n] = (span){s, e};
    n++;
    if (p == le) break;
    p++;
  }
  return n;
}

static int parse_header(btw_comfort_reader *r, span *f, int n) {
  char field[MAX_FIELDS][64];
  for (int i = 0; i < n; i++) {
    size_t len = (size_t)(f[i].e - f[i].s);
    if (len > 63) len = 63;
    memcpy(field[i], f[i].s, len);
    field[i][len] = '\0';
  }
  for (int k = 0; k < 4; k++) {
    r->col[k] = -1;
    for (int i = 0; i < n; i++)
      if (name_matches(field[i], r->names[k])) {
        if (r->col[k] >= 0) return rfail(r, "header: column '%s' appears twice", r->names[k]);
        r->col[k] = i;
      }
    if (r->col[k] < 0) {
      char found[300] = "", q[200];
      for (int i = 0; i < n; i++) {
        size_t len = strlen(found);
        snprintf(found + len, sizeof found - len, "%s%s", i ? ", " : "",
                 quoted(f[i].s, f[i].e, q, sizeof q));
      }
      return rfail(r, "header has no column '%s' (expected columns %s, %s, %s, %s; found %s)",
                   r->names[k], r->names[0], r->names[1], r->names[2], r->names[3], found);
    }
  }
  r->nfields = n;
  return 0;
}

/* A hint for the usual cause of a wrong field count. */
static const char *count_hint(const char *l, const char *le) {
  if (memchr(l, ';', (size_t)(le - l)) && memchr(l, ',', (size_t)(le - l)))
    return " — the line has both ';' and ',': decimal commas? (write 0.5, not 0,5; e.g. "
           "sed 's/,/./g' on a ';'-separated file)";
  return "";
}

/* Parse one data line [l, le) into v[4]: 0, or an error. */
static int data_line(btw_comfort_reader *r, char *l, char *le, int delimited, double v[4]) {
  span f[MAX_FIELDS];
  int n = split(l, le, delimited, f, MAX_FIELDS);
  if (n > MAX_FIELDS) return rfail(r, "more than %d fields on a line", MAX_FIELDS);
  if (!r->header_done) {
    r->header_done = 1;
    double x;
    if (number(f[0].s, f[0].e, r->ld, &x) != 0) {
      r->had_header = 1;
      int rc = parse_header(r, f, n);
      if (rc) return rc;
      memset(r->want, -1, sizeof r->want);
      for (int k = 0; k < 4; k++) r->want[r->col[k]] = (signed char)k;
      return 1; /* not a data line */
    }
    if (!r->defaults) {
      char q[200];
      return rfail(r, "--columns given but the file has no header line (first data line: %s)",
                   quoted(f[0].s, f[0].e, q, sizeof q));
    }
    r->nfields = 4;
    for (int k = 0; k < 4; k++) r->col[k] = k;
  }
  if (n != r->nfields)
    return rfail(r, "expected %d columns (%s), found %d%s", r->nfields,
                 r->had_header ? "as the header" : "t, ax, ay, az", n, count_hint(l, le));
  for (int k = 0; k < 4; k++) {
    span *s = &f[r->col[k]];
    double x;
    if (number(s->s, s->e, r->ld, &x) != 0 || !isfinite(x)) {
      char q[200];
      int bad = number(s->s, s->e, r->ld, &x) != 0;
      return rfail(r, "column %d ('%s') = %s: expected a %snumber%s", r->col[k] + 1, r->names[k],
                   quoted(s->s, s->e, q, sizeof q), bad ? "" : "finite ",
                   bad ? count_hint(l, le) : "");
    }
    v[k] = x;
  }
  return 0;
}

/* The time checks of a new row. */
static int check_time(btw_comfort_reader *r, double t) {
  btw_comfort_record_info *s = &r->info;
  if (s->rows == 0) {
    s->t_first = t;
  } else {
    double dt = t - r->prev_t;
    if (!(dt > 0.0))
      return rfail(r, "time %.9g s is not after the previous %.9g s: time must increase", t,
                   r->prev_t);
    if (s->rows == 1) s->dt_first = dt;
    if (fabs(dt - s->dt_first) > 0.25 * s->dt_first)
      return rfail(r,
                   "sampling interval %.6g s differs from the first interval %.6g s by more "
                   "than 25 %%: expected uniform sampling (a gap or a repeated block?)",
                   dt, s->dt_first);
    if (dt < s->dt_min) s->dt_min = dt;
    if (dt > s->dt_max) s->dt_max = dt;
  }
  r->prev_t = t;
  s->t_last = t;
  s->rows++;
  return 0;
}

int btw_comfort_reader_read(btw_comfort_reader *r, double *t, double *ax, double *ay, double *az,
                            size_t max, size_t *n) {
  *n = 0;
  if (r->status) return r->status;
  while (*n < max) {
    char *nl = memchr(r->cur, '\n', (size_t)(r->end - r->cur));
    if (!nl) {
      if (!r->eof && (size_t)(r->end - r->cur) <= BTW_COMFORT_LINE_MAX) {
        int rc = refill(r);
        if (rc) return rc;
        continue;
      }
      if (r->cur == r->end) break; /* end of file */
      nl = r->end;                 /* a last line without its newline, or too long */
    }
    if (nl - r->cur > BTW_COMFORT_LINE_MAX) {
      r->line++;
      return rfail(r, "line longer than %d bytes: expected one sample per line",
                   BTW_COMFORT_LINE_MAX);
    }
    char *l = r->cur, *le = nl;
    r->cur = nl < r->end ? nl + 1 : nl;
    r->line++;
    if (r->line == 1 && le - l >= 3 && !memcmp(l, "\xEF\xBB\xBF", 3)) l += 3;
    while (le > l && le[-1] == '\r') le--; /* CRLF */
    while (l < le && (*l == ' ' || *l == '\t' || *l == '\r')) l++;
    if (l == le || *l == '#') continue;
    int delimited = memchr(l, ',', (size_t)(le - l)) || memchr(l, ';', (size_t)(le - l));
    double v[4];
    int rc = data_line(r, l, le, delimited, v);
    if (rc > 0) continue; /* the header */
    if (rc) return rc;
    if ((rc = check_time(r, v[0]))) return rc;
    t[*n] = v[0];
    ax[*n] = v[1];
    ay[*n] = v[2];
    az[*n] = v[3];
    ++*n;
  }
  return 0;
}
