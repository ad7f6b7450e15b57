/* fuzz_util.c — the private folder, quiet contexts, the schema cache and
 * input splitting of the fuzz targets (fuzz_util.h).  The folder and the
 * schema cache are the process state here: made on first use, removed and
 * freed at exit.
 *
 * Why the schema cache does not weaken the study target.  Every input still
 * gets a fresh context (fuzz_ctx): a context carries the last error and
 * status, and one kept across inputs would carry them from one input to the
 * next (a failure without a message could pass on the previous message), so
 * the contexts are not shared — only the cache is lent to each.  What the
 * cache keeps between inputs is the schema compiled from the shipped XSD,
 * and nothing an input controls: the targets always pass schema NULL (the
 * default path, one key), the XSD files are the repository's, and a
 * validation only reads a compiled schema (its state lives in the
 * validation context, freed per input; libxml2 assembles no further schema
 * from a document's xsi:schemaLocation when it is given one).  Leaks stay
 * visible: whatever a load allocates apart from the compiled schema is
 * freed by the end of the input or is a leak as before; the compiled schema
 * is reachable from `schemas` (LSan does not count it) and freed at exit.
 * The one thing reachability would hide — the cache growing per input,
 * e.g. a key that never matches — is what fuzz_schemas_check() aborts on. */
#define _POSIX_C_SOURCE 200809L
#include "fuzz_util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libxml/xmlerror.h>

#include "config.h"

#define MAX_NAMES 8

/* every name a target writes (fuzz_file), to clean a dead run's folder */
static const char *const file_names[] = {"study.xml", "routes.rou.xml", "bridge.modal", "back.modal",
                                         "nodes.txt", "modes.txt", "freqs.txt", "vtypes.xml",
                                         "record.csv"};

static btw_schema_cache *schemas;
static char dir[512];
static char paths[MAX_NAMES][600];
static size_t n_paths;
static FILE *devnull;

static void cleanup(void) {
  for (size_t i = 0; i < n_paths; i++) unlink(paths[i]);
  if (dir[0]) rmdir(dir);
  if (devnull) fclose(devnull);
  btw_schema_cache_destroy(schemas);
  schemas = NULL;
}

const char *fuzz_dir(void) {
  if (dir[0]) return dir;
  /* memory, not a disk: a fuzzer rewrites its files thousands of times a
   * second (on this machine's disk /tmp gave 250 runs/s, /dev/shm 5600) */
  const char *tmp = getenv("BTW_FUZZ_TMP");
  struct stat st;
  if (!tmp || !*tmp) tmp = stat("/dev/shm", &st) == 0 && S_ISDIR(st.st_mode) && !access("/dev/shm", W_OK) ? "/dev/shm" : getenv("TMPDIR");
  if (!tmp || !*tmp) tmp = "/tmp";
  /* a crash ends the process without atexit: remove what dead runs left */
  DIR *d = opendir(tmp);
  for (struct dirent *e; d && (e = readdir(d));) {
    long pid = 0;
    char stale[600];
    if (sscanf(e->d_name, "btwfuzz.%ld", &pid) == 1 && pid > 0 && kill((pid_t)pid, 0) != 0 && errno == ESRCH) {
      for (size_t i = 0; i < sizeof file_names / sizeof *file_names; i++) {
        snprintf(stale, sizeof stale, "%s/%s/%s", tmp, e->d_name, file_names[i]);
        unlink(stale);
      }
      snprintf(stale, sizeof stale, "%s/%s", tmp, e->d_name);
      rmdir(stale);
    }
  }
  if (d) closedir(d);
  snprintf(dir, sizeof dir, "%s/btwfuzz.%ld", tmp, (long)getpid());
  if (mkdir(dir, 0700) != 0 && errno != EEXIST) {
    perror(dir);
    abort();
  }
  atexit(cleanup);
  return dir;
}

/* libxml2 writes an error it raises outside a parser context to stderr,
 * a second line next to btwsim's message: the parsers must catch them. */
static void stray_xml_error(void *data, const char *fmt, ...) {
  (void)data;
  fprintf(stderr, "fuzz: libxml2 error reached its generic handler (stderr): %s\n", fmt);
  abort();
}

void fuzz_ctx(btw_ctx *ctx) {
  xmlSetGenericErrorFunc(NULL, stray_xml_error);
  btw_ctx_init(ctx);
  ctx->verbosity = BTW_QUIET;
  if (!devnull && !(devnull = fopen("/dev/null", "w"))) abort();
  ctx->log = devnull;
}

void fuzz_schemas(btw_ctx *ctx) {
  if (!schemas) {
    btw_ctx c;
    btw_ctx_init(&c);
    if (btw_schema_cache_create(&c, &schemas)) abort();
    fuzz_dir(); /* registers cleanup() with atexit */
  }
  ctx->schemas = schemas;
}

void fuzz_schemas_check(void) {
  if (btw_schema_cache_count(schemas) > 1) {
    fprintf(stderr, "fuzz: the schema cache holds %zu schemas, expected at most 1\n",
            btw_schema_cache_count(schemas));
    abort();
  }
}

const char *fuzz_file(const char *name, const void *data, size_t n) {
  char path[600];
  snprintf(path, sizeof path, "%s/%s", fuzz_dir(), name);
  size_t i = 0;
  while (i < n_paths && strcmp(paths[i], path)) i++;
  if (i == n_paths) {
    if (n_paths == MAX_NAMES) abort();
    snprintf(paths[n_paths++], sizeof paths[0], "%s", path);
  }
  int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) {
    perror(path);
    abort();
  }
  const char *p = data;
  while (n) {
    ssize_t w = write(fd, p, n);
    if (w <= 0) {
      perror(path);
      abort();
    }
    p += w, n -= (size_t)w;
  }
  close(fd);
  return paths[i];
}

size_t fuzz_split(const uint8_t *data, size_t size, const char *sep, const uint8_t **part,
                  size_t *len, size_t max) {
  size_t k = 0, start = 0, ls = strlen(sep);
  for (size_t i = 0; k + 1 < max && i + ls <= size; i++)
    if (!memcmp(data + i, sep, ls)) {
      part[k] = data + start, len[k] = i - start, k++;
      start = i + ls;
      i = start - 1;
    }
  part[k] = data + start, len[k] = size - start;
  return k + 1;
}

void fuzz_check(const btw_ctx *ctx, int rc, const char *what) {
  if (rc != 0 && !ctx->message[0]) {
    fprintf(stderr, "fuzz: %s failed (%d) without a message\n", what, rc);
    abort();
  }
}
