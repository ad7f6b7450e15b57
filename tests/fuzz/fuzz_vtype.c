/* fuzz_vtype.c — SUMO vType files (src/config) and the vehicle parameters
 * read from them (src/vehicle).
 *
 * Input: a vType file (root <routes> or <additional>).  Every vType read is
 * built as a vehicle model three ways (defaults; simplified seat; comfort
 * at the occupant, S-path off), which reads and range-checks each of its
 * dynamic <param>s; a model that builds must have DOFs and wheels, and its
 * aerodynamic tables (src/wind, Eqs. 18-19: btw.wind.psi, btw.aero.C*) are
 * read and interpolated at a few yaw angles: finite coefficients.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "config.h"
#include "fuzz_util.h"
#include "vehicle.h"
#include "wind.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  btw_ctx ctx;
  fuzz_ctx(&ctx);
  btw_vtype_set set = {0};
  int rc = btw_vtypes_load(&ctx, fuzz_file("vtypes.xml", data, size), &set);
  fuzz_check(&ctx, rc, "btw_vtypes_load");
  for (size_t i = 0; i < set.n; i++)
    for (int way = 0; way < 3; way++) {
      btw_vehicle_opts o;
      btw_vehicle_opts_default(&o);
      if (way == 1) o.seat = BTW_SEAT_SIMPLIFIED;
      if (way == 2) o.comfort_point = BTW_COMFORT_AT_OCCUPANT, o.spath = 0;
      btw_vehicle *v = NULL;
      btw_clear_error(&ctx);
      rc = btw_vehicle_create(&ctx, &set.types[i], &o, &v);
      fuzz_check(&ctx, rc, "btw_vehicle_create");
      if (rc) continue;
      if (!(v->n_dof > 0) || !(v->n_wheels > 0) || !isfinite(v->length) || !isfinite(v->ref_from_front)) {
        fprintf(stderr, "fuzz: vType '%s' built a model with n_dof %d, %d wheels\n", set.types[i].id,
                v->n_dof, v->n_wheels);
        abort();
      }
      if (way == 0) {
        btw_vehicle_aero a;
        rc = btw_vehicle_aero_from_vtype(&ctx, &set.types[i], v->frontal_area, v->h_aero, &a);
        fuzz_check(&ctx, rc, "btw_vehicle_aero_from_vtype");
        const double psi[] = {0, 0.3, -1.0, 3.14159, 4.0, 100.0};
        for (size_t k = 0; !rc && a.n && k < sizeof psi / sizeof *psi; k++) {
          double C[BTW_AERO_N];
          btw_vehicle_aero_coeffs(&a, psi[k], C);
          for (int c = 0; c < BTW_AERO_N; c++)
            if (!isfinite(C[c])) {
              fprintf(stderr, "fuzz: vType '%s': coefficient %d at psi %g not finite\n",
                      set.types[i].id, c, psi[k]);
              abort();
            }
        }
      }
      btw_vehicle_destroy(v);
    }
  btw_vtypes_clear(&set);
  return 0;
}
