/* fuzz_util.h — what every fuzz target of tests/fuzz/ shares.
 *
 * A target is one LLVMFuzzerTestOneInput over one parser.  btwsim's parsers
 * read files, so a target writes the input (or the parts it splits it into)
 * to files in a private folder made once per process and removed at exit,
 * and calls the parser on those paths; the folder, btwfuzz.<pid>, is under
 * $BTW_FUZZ_TMP, else /dev/shm (memory), else $TMPDIR or /tmp, and folders
 * of runs that died are removed when the next one starts.  Contexts are quiet and log to
 * /dev/null: a fuzzer runs millions of inputs.
 *
 * Invariants checked by every target (the house rule "one clear line"): a
 * call that fails leaves a non-empty message in the context, and libxml2
 * never writes to stderr itself (its generic error handler aborts).  A
 * violation aborts, so libFuzzer stores the input as a crash.
 */
#ifndef BTW_FUZZ_UTIL_H
#define BTW_FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>

#include "core.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A quiet context (no log output, seed 1). */
void fuzz_ctx(btw_ctx *ctx);
/* Lend ctx the process's schema cache (config.h; made on first use, freed
 * at exit): the shipped XSD is compiled once per process, not per input.
 * fuzz_schemas_check() aborts if the cache holds more than the one schema
 * the targets use (fuzz_util.c says why that matters). */
void fuzz_schemas(btw_ctx *ctx);
void fuzz_schemas_check(void);
/* Write `n` bytes to `name` in the private folder; returns its path (valid
 * until the next call with the same name; at most 8 names per target). */
const char *fuzz_file(const char *name, const void *data, size_t n);
/* The private folder (made on first use). */
const char *fuzz_dir(void);
/* Split data at every occurrence of `sep` into at most `max` parts (the
 * last part keeps the rest, separators included); returns the count. */
size_t fuzz_split(const uint8_t *data, size_t size, const char *sep, const uint8_t **part,
                  size_t *len, size_t max);
/* The failure invariant: rc != 0 needs ctx->message; aborts otherwise. */
void fuzz_check(const btw_ctx *ctx, int rc, const char *what);

#endif
