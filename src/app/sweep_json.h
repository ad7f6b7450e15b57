/* sweep_json.h — the little JSON that `btwsim sweep` reads back: each
 * case's summary.json (written by run_record.c).  Private to src/app.
 *
 * A parsed value keeps a number as the text it was written with, so the
 * sweep's tables copy every figure verbatim (no reformatting, no rounding:
 * the table of a sweep run serially, with --jobs or on MPI is byte for byte
 * the same).  Objects keep their keys in file order.  Depth is capped (64)
 * and the whole document must be one value; anything else is a parse error.
 */
#ifndef BTW_SWEEP_JSON_H
#define BTW_SWEEP_JSON_H

#include <stddef.h>
#include <stdio.h>

typedef enum { SJ_NULL, SJ_BOOL, SJ_NUM, SJ_STR, SJ_ARR, SJ_OBJ } sj_type;

typedef struct sj_val {
  sj_type t;
  char *s;              /* number text, string value (UTF-8), "true"/"false" */
  size_t n;             /* items of an array or object */
  char **keys;          /* object keys, n of them */
  struct sj_val *items; /* array items / object values */
} sj_val;

/* Parse `text` (NUL-terminated); NULL on a syntax error or out of memory. */
sj_val *sj_parse(const char *text);
/* Read and parse a file; NULL when it cannot be read or parsed. */
sj_val *sj_parse_file(const char *path);
void sj_free(sj_val *v);

/* The value of `key` in an object (NULL: absent or `v` not an object). */
const sj_val *sj_get(const sj_val *v, const char *key);
/* Item i of an array (NULL when out of range or not an array). */
const sj_val *sj_at(const sj_val *v, size_t i);

/* Write a number or null value as it was read (anything else: null). */
void sj_write_num(FILE *f, const sj_val *v);

#endif /* BTW_SWEEP_JSON_H */
