/* run_prescribed.h — private to src/app: the prescribed crossings of
 * `btwsim run` (<run><prescribed>), in their own file so the fuzz target
 * tests/fuzz/fuzz_prescribed.c can call the parser alone.
 *
 * <prescribed deckStart routes> holds <vehicle vtype lane front depart speed
 * accel> elements, and `routes` names a SUMO route file whose <vehicle type
 * departLane departPos depart departSpeed> elements (numbers only) are read
 * the same way: departPos is the front's road coordinate (the route's first
 * edge starts the road) and the vehicle keeps its departSpeed.  The route
 * file resolves relative to the study and is parsed like every XML btwsim
 * reads (no DTD, no entities, no network: config.h).  Messages about a
 * route-file vehicle name the route file.
 */
#ifndef BTW_APP_RUN_PRESCRIBED_H
#define BTW_APP_RUN_PRESCRIBED_H

#include "config.h"
#include "solver.h"

/* The vehicle class of vType `vtype` for the vehicle at `where` (of `cfg`,
 * the file a message about it names): its index and reference point. */
typedef int (*run_class_fn)(void *ud, const char *vtype, const btw_config *cfg,
                            const btw_cfg_node *where, int *cls, double *ref_from_front);

/* Read <prescribed> `pr` of the study `cfg` for a deck of n_lanes lanes:
 * *deck_start (m, road coordinate of deck x = 0), then *n vehicles into
 * *pv and their classes into *cls (malloc'ed; ids 0..n-1 in order, the
 * study's first).  On failure *pv and *cls are NULL, *n is 0. */
int run_prescribed_read(btw_ctx *ctx, const btw_config *cfg, const btw_cfg_node *pr,
                        size_t n_lanes, run_class_fn class_of, void *ud, double *deck_start,
                        btw_prescribed **pv, int **cls, size_t *n);

#endif
