/* test_core_streams.c — random streams never collide (issue 11).
 *
 * 10⁶ stream names of the patterns the code uses — per vehicle
 * ("tyre-s/veh%d", src/app/cmd_run.c), per lane ("road/lane%d",
 * src/road/road.c), per vType ("tyre-s/<id>", src/vehicle/vehicle.c) and
 * the module streams (traffic, wind, ride) — under one master seed give 10⁶
 * distinct 64-bit stream seeds and 10⁶ distinct first outputs.  A "first
 * output" is the first two 32-bit draws of the stream as one 64-bit number:
 * one 32-bit draw alone would repeat by the birthday bound (~116 equal
 * pairs expected among 10⁶), whatever the seeding.  With seeds folded to 32
 * bits (before this test) two streams whose seeds fold alike are the same
 * stream, and ~116 such pairs appear among 10⁶ names: the test fails. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "core.h"

enum { N_NAMES = 1000000 };

static const char *const modules[] = {"traffic/rule", "traffic/placement", "wind/u",  "wind/w",
                                      "wind/u/walk",  "wind/w/walk",       "tyre-s/ride", "traffic",
                                      "tyre-s/heavy_truck", "tyre-s/light_truck", "tyre-s/sedan"};

/* The i-th name: the module streams, then lanes, vTypes and vehicles. */
static void name_of(size_t i, char *buf, size_t cap) {
  size_t nm = sizeof modules / sizeof *modules;
  if (i < nm) snprintf(buf, cap, "%s", modules[i]);
  else if (i < nm + 1000) snprintf(buf, cap, "road/lane%zu", i - nm);
  else if (i < nm + 11000) snprintf(buf, cap, "tyre-s/vtype_%zu", i - nm - 1000);
  else snprintf(buf, cap, "tyre-s/veh%zu", i - nm - 11000);
}

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

static size_t equal_neighbours(uint64_t *v, size_t n) {
  qsort(v, n, sizeof *v, cmp_u64);
  size_t eq = 0;
  for (size_t i = 1; i < n; i++) eq += v[i] == v[i - 1];
  return eq;
}

static void test_million_streams_distinct(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  uint64_t *seeds = malloc(N_NAMES * sizeof *seeds), *first = malloc(N_NAMES * sizeof *first);
  assert_non_null(seeds);
  assert_non_null(first);
  char name[64];
  for (size_t i = 0; i < N_NAMES; i++) {
    name_of(i, name, sizeof name);
    seeds[i] = btw_stream_seed(ctx.seed, name);
    gsl_rng *r = btw_rng_create(&ctx, name);
    assert_non_null(r);
    uint64_t hi = gsl_rng_get(r), lo = gsl_rng_get(r);
    first[i] = hi << 32 | lo;
    btw_rng_destroy(r);
  }
  size_t eq_seeds = equal_neighbours(seeds, N_NAMES), eq_first = equal_neighbours(first, N_NAMES);
  printf("%d stream names: %zu equal seeds, %zu equal first outputs\n", N_NAMES, eq_seeds, eq_first);
  assert_int_equal(eq_seeds, 0);
  assert_int_equal(eq_first, 0);
  free(seeds), free(first);
}

/* Vehicle streams whose 64-bit seeds fold to the same 32 bits (the old
 * seeding: s ^ s >> 32) are different streams now: the pairs are found by
 * search among 2·10⁵ vehicle names (~4.7 expected). */
static void test_seeds_equal_when_folded_differ(void **state) {
  (void)state;
  btw_ctx ctx;
  btw_ctx_init(&ctx);
  enum { N = 200000 };
  uint64_t *fold = malloc(N * sizeof *fold);
  assert_non_null(fold);
  char name[64];
  for (size_t i = 0; i < N; i++) {
    snprintf(name, sizeof name, "tyre-s/veh%zu", i);
    uint64_t s = btw_stream_seed(1, name);
    fold[i] = (s ^ (s >> 32)) & 0xffffffffu;
    fold[i] = fold[i] << 32 | i; /* keep the index with the folded seed */
  }
  qsort(fold, N, sizeof *fold, cmp_u64);
  size_t found = 0;
  for (size_t i = 1; i < N && found < 3; i++) {
    if (fold[i] >> 32 != fold[i - 1] >> 32) continue;
    char a[64], b[64];
    snprintf(a, sizeof a, "tyre-s/veh%llu", (unsigned long long)(fold[i - 1] & 0xffffffffu));
    snprintf(b, sizeof b, "tyre-s/veh%llu", (unsigned long long)(fold[i] & 0xffffffffu));
    gsl_rng *ra = btw_rng_create(&ctx, a), *rb = btw_rng_create(&ctx, b);
    int same = 1;
    for (int k = 0; k < 8; k++) same &= gsl_rng_get(ra) == gsl_rng_get(rb);
    printf("'%s' and '%s' fold to the same 32-bit seed: %s streams\n", a, b, same ? "the same" : "different");
    assert_false(same);
    btw_rng_destroy(ra), btw_rng_destroy(rb);
    found++;
  }
  assert_true(found > 0);
  free(fold);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_million_streams_distinct),
      cmocka_unit_test(test_seeds_equal_when_folded_differ),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
