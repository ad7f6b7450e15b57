/* fuzz_comfort_csv.c — `btwsim comfort`'s record reader (src/comfort/record.c).
 *
 * Input: an acceleration record.  A first byte 0x01 (dropped) asks for the
 * column names time, acc_x, acc_y, acc_z instead of the defaults, as
 * `--columns` does.  The rows are read in blocks of 1 to 8 (from the input's
 * length), and every row handed out must be finite with time increasing.
 * The number parser is also checked against its oracle: on an input of up
 * to 64 bytes without blanks or NULs, btw_comfort_parse_number must accept
 * exactly what strtod reads whole, and give strtod's double bit for bit.
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "comfort_impl.h"
#include "fuzz_util.h"

static void number_oracle(const uint8_t *data, size_t size) {
  if (size == 0 || size > 64) return;
  char s[65];
  for (size_t i = 0; i < size; i++) {
    if (!data[i] || isspace(data[i])) return;
    s[i] = (char)data[i];
  }
  s[size] = '\0';
  char *end;
  double want = strtod(s, &end);
  int ok = end == s + size;
  double got = 0;
  int rc = btw_comfort_parse_number(s, s + size, &got);
  if ((rc == 0) != ok ||
      (ok && memcmp(&got, &want, sizeof got) && !(isnan(got) && isnan(want)))) {
    fprintf(stderr, "fuzz: '%s': parser %s %.17g, strtod %s %.17g\n", s, rc ? "refuses" : "accepts",
            got, ok ? "accepts" : "refuses", want);
    abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  number_oracle(data, size);
  static const char *const other[4] = {"time", "acc_x", "acc_y", "acc_z"};
  const char *const *names = NULL;
  if (size && data[0] == 1) names = other, data++, size--;
  btw_ctx ctx;
  fuzz_ctx(&ctx);
  btw_comfort_reader *r = NULL;
  int rc = btw_comfort_reader_open(&ctx, fuzz_file("record.csv", data, size), names, &r);
  fuzz_check(&ctx, rc, "btw_comfort_reader_open");
  if (rc) return 0;
  size_t block = 1 + size % 8, n, total = 0;
  double t[8], ax[8], ay[8], az[8], prev = -INFINITY;
  while (!(rc = btw_comfort_reader_read(r, t, ax, ay, az, block, &n)) && n) {
    for (size_t i = 0; i < n; i++) {
      if (!isfinite(t[i]) || !isfinite(ax[i]) || !isfinite(ay[i]) || !isfinite(az[i]) || !(t[i] > prev)) {
        fprintf(stderr, "fuzz: row %zu: t %g after %g, a = %g %g %g\n", total + i + 1, t[i], prev,
                ax[i], ay[i], az[i]);
        abort();
      }
      prev = t[i];
    }
    total += n;
  }
  fuzz_check(&ctx, rc, "btw_comfort_reader_read");
  btw_comfort_record_info info;
  btw_comfort_reader_info(r, &info);
  if (!rc && info.rows != total) abort();
  btw_comfort_reader_close(r);
  return 0;
}
