/* vehicle_impl.h — private to src/vehicle/: parameter reading, assembly
 * helpers and the models' constructors.  Never included outside the module.
 *
 * Invariant: a model constructor fills every field of `struct btw_vehicle`
 * except ops/type_id (set by btw_vehicle_create), allocating its arrays in
 * one `veh_store` that btw_vehicle_destroy frees.
 */
#ifndef BTW_VEHICLE_IMPL_H
#define BTW_VEHICLE_IMPL_H

#include "vehicle.h"

#define VEH_G 9.81 /* m/s², gravitational acceleration */
#define VEH_PI 3.14159265358979323846

/* Storage a model allocates for the public arrays of struct btw_vehicle. */
typedef struct veh_store {
  double *M, *C, *K, *fg; /* n×n column-major, n */
  double *out_maps;       /* n_out × 3 × n */
  btw_wheel *wheels;
  btw_vehicle_output *outputs;
  const char **dof_names;
} veh_store;

/* Allocate the store for n DOFs, nw wheels, no outputs. 0 or BTW_ENOMEM. */
int veh_store_alloc(btw_ctx *ctx, veh_store *s, int n, int nw, int n_out);
void veh_store_free(veh_store *s);

/* Read every param of `table` (all required) into vals[]; positive ones
 * must be > 0.  Errors name file, line, vType id and key. */
int veh_read_params(btw_ctx *ctx, const btw_vtype *vt, const btw_vehicle_param_info *table,
                    size_t n, double *vals);
/* Warn about every btw.* key neither in `table` nor owned elsewhere. */
void veh_warn_unknown(const btw_ctx *ctx, const btw_vtype *vt, const btw_vehicle_param_info *table,
                      size_t n);

/* A linear combination of DOFs (a spring's elongation, a point's motion). */
typedef struct veh_lin {
  int n;
  int idx[8];
  double c[8];
} veh_lin;

/* Motion of a rigid-body point at (a, b, c) from the body reference, along
 * axis d (0 x, 1 y, 2 z), for body DOFs base+0..5 = x, y, z, roll (about x),
 * pitch (about y), yaw (about z): u = u_0 + θ × r, small rotations. */
veh_lin veh_body_point(int base, double a, double b, double c, int d);
/* e − q_j */
veh_lin veh_minus_dof(veh_lin e, int j);
veh_lin veh_dof(int j);
/* A += k·e·eᵀ (n×n column-major): the Hessian of ½ k e². */
void veh_add_quadratic(double *A, int n, const veh_lin *e, double k);
/* Row map (1×n) of e into row `row` of a 3×n row-major map. */
void veh_set_map_row(double *map, int n, int row, const veh_lin *e);

/* Gim & Nikravesh (1990) brush-model force magnitude for slip S >= 0,
 * slip stiffness Cs and friction limit Fmax: f = Cs S l² + Fmax(1 − 3l² + 2l³),
 * l = max(0, 1 − Cs S/(3 Fmax)).  *dfdS = Cs l², *dfdF = 1 − 3l² + 2l³. */
double veh_gim(double Cs, double S, double Fmax, double *dfdS, double *dfdF);

/* The models. */
int veh_truck24_create(btw_ctx *ctx, const btw_vtype *vt, const btw_vehicle_opts *o,
                       btw_vehicle *v);
int veh_mass3_create(btw_ctx *ctx, const btw_vtype *vt, const btw_vehicle_opts *o,
                     btw_vehicle *v);
extern const btw_vehicle_ops veh_truck24_ops;
extern const btw_vehicle_ops veh_mass3_ops;
extern const btw_vehicle_param_info veh_truck24_params[];
extern const size_t veh_truck24_n_params;
extern const btw_vehicle_param_info veh_mass3_params[];
extern const size_t veh_mass3_n_params;

/* Draw the S-path (Eq. 5) from the vehicle's stream: amplitude, wavelength
 * and phase uniform in [amin, amax], [lmin, lmax], [0, 2π). */
int veh_draw_spath(btw_ctx *ctx, const btw_vtype *vt, const btw_vehicle_opts *o, double amin,
                   double amax, double lmin, double lmax, btw_vehicle *v);
/* y_s and its rate at absolute position x for speed V. */
void veh_spath(const btw_vehicle *v, double x, double speed, double *ys, double *ysd);
/* The same for wheel w of the motion m, from m's cache when prepared. */
void veh_spath_wheel(const btw_vehicle *v, const btw_vehicle_motion *m, int w, double *ys, double *ysd);

/* max/min without libm's NaN rules (the hot loops only see numbers) */
static inline double veh_max(double a, double b) { return a > b ? a : b; }
static inline double veh_min(double a, double b) { return a < b ? a : b; }

/* A radial tyre spring k with damper c at a penetration pen > 0 (rate pend):
 * the force pushes, never pulls, and the damper fades in over the first
 * BTW_VEHICLE_CONTACT_RAMP of compression, so the force is continuous
 * where a wheel meets the road.  (A Kelvin-Voigt tyre would take a step of
 * c·pend at touch-down; Newton's iterations then cycle between the two
 * sides of the step for ever — a sedan at 37.5 m/s on the year-13 surface.)
 * Returns the force and its tangents -dF/dr (r = -pen) and -dF/drdot. */
#define VEH_CONTACT_RAMP 1e-3 /* m */
static inline double veh_radial(double k, double c, double pen, double pend, double *kt, double *ct) {
  const double ramp = pen < VEH_CONTACT_RAMP ? pen / VEH_CONTACT_RAMP : 1.0;
  const double f = k * pen + c * ramp * pend;
  if (f <= 0) { /* separating faster than the spring extends: no pull */
    *kt = *ct = 0;
    return 0;
  }
  *kt = k + (pen < VEH_CONTACT_RAMP ? c * pend / VEH_CONTACT_RAMP : 0.0);
  *ct = c * ramp;
  return f;
}

#endif /* BTW_VEHICLE_IMPL_H */
