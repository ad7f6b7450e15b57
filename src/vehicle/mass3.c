/* mass3.c — the single-mass 3-D vehicle of the paper (Fig. 5, Table 2) for
 * sedans and light trucks/buses.
 *
 * DOFs 0–2: x, y, z of the sprung mass (absolute, from the unloaded state,
 * z up).  Its x, y and z springs and dampers join the mass to one contact
 * point on the lane axis (wheel 0 at x = 0, y = 0), so M = m·I and the
 * constant K = C = 0: all elasticity is in the contact force, which is the
 * model's only nonlinearity — the vertical spring–damper cannot pull (the
 * vehicle may lift off):  F_z = max(0, k_z p + c_z ṗ) for p = z_s − z > 0;
 * while it is lifted the x and y springs carry nothing either.
 * Laterally the contact point may follow the S-shaped path of Eq. 5 (off in
 * the shipped vTypes: the paper gives it for the truck tyres only).
 * The comfort point is the mass itself.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vehicle_impl.h"

enum { P_MASS, P_KX, P_KY, P_KZ, P_CX, P_CY, P_CZ, P_HCG, P_AREA, P_SP_ON, P_SP_AMIN, P_SP_AMAX,
       P_SP_LMIN, P_SP_LMAX, P_COUNT };

#define BIG 1e12
const btw_vehicle_param_info veh_mass3_params[] = {
    {"btw.body.mass", "kg", "sprung mass (Table 2)", 0, BIG, 1},
    {"btw.susp.kx", "N/m", "longitudinal stiffness K_sx (Table 2)", 0, BIG, 1},
    {"btw.susp.ky", "N/m", "lateral stiffness K_sy (Table 2)", 0, BIG, 1},
    {"btw.susp.kz", "N/m", "vertical stiffness K_sz (Table 2)", 0, BIG, 1},
    {"btw.susp.cx", "N·s/m", "longitudinal damping C_sx (Table 2)", 0, BIG, 0},
    {"btw.susp.cy", "N·s/m", "lateral damping C_sy (Table 2)", 0, BIG, 0},
    {"btw.susp.cz", "N·s/m", "vertical damping C_sz (Table 2)", 0, BIG, 0},
    {"btw.body.hcg", "m", "CG height above the road (h_v of Eq. 18)", 0, 10, 1},
    {"btw.aero.area", "m²", "frontal area A (Eq. 18)", 0, 100, 1},
    {"btw.spath", "0/1", "S-shaped path of Eq. 5 for the contact point on (1) or off (0)", 0, 1, 0},
    {"btw.spath.aMin", "m", "S-path amplitude, lower bound", 0, 1, 0},
    {"btw.spath.aMax", "m", "S-path amplitude, upper bound", 0, 1, 0},
    {"btw.spath.lMin", "m", "S-path wavelength, lower bound", 0, 1000, 1},
    {"btw.spath.lMax", "m", "S-path wavelength, upper bound", 0, 1000, 1},
};
const size_t veh_mass3_n_params = sizeof veh_mass3_params / sizeof *veh_mass3_params;
_Static_assert(sizeof veh_mass3_params / sizeof *veh_mass3_params == P_COUNT,
               "param table and enum disagree");

typedef struct mass3 {
  veh_store st;
  double p[P_COUNT];
} mass3;

static void mass3_destroy(void *impl) {
  mass3 *m = impl;
  if (!m) return;
  veh_store_free(&m->st);
  btw_free(m);
}

BTW_HOT static int mass3_contact(const btw_vehicle *v, const btw_vehicle_motion *mo, const double *q,
                         const double *qd, const btw_wheel_input *in, btw_wheel_force *out) {
  const mass3 *m = v->impl;
  const double *p = m->p;
  btw_wheel_force *o = &out[0];
  memset(o, 0, sizeof *o);
  double ys, ysd;
  veh_spath_wheel(v, mo, 0, &ys, &ysd);
  double pen = in->z[0] - q[2], pend = in->zd[0] - qd[2];
  if (pen > 0) {
    o->V += 0.5 * p[P_KZ] * pen * pen;
    double kt, ct, f = veh_radial(p[P_KZ], p[P_CZ], pen, pend, &kt, &ct);
    if (f > 0) {
      o->F[2] = f;
      o->K[8] = kt, o->C[8] = ct;
      o->n_contact = 1;
    }
  }
  if (!o->n_contact) return 0; /* airborne: no horizontal force either */
  double rx = q[0] - in->x, rxd = qd[0] - in->xd;
  double ry = q[1] - in->y - ys, ryd = qd[1] - in->yd - ysd;
  o->F[0] = -(p[P_KX] * rx + p[P_CX] * rxd);
  o->F[1] = -(p[P_KY] * ry + p[P_CY] * ryd);
  o->K[0] = p[P_KX], o->C[0] = p[P_CX];
  o->K[4] = p[P_KY], o->C[4] = p[P_CY];
  o->V += 0.5 * p[P_KX] * rx * rx + 0.5 * p[P_KY] * ry * ry;
  return 0;
}

const btw_vehicle_ops veh_mass3_ops = {"mass3", mass3_contact, mass3_destroy};

int veh_mass3_create(btw_ctx *ctx, const btw_vtype *vt, const btw_vehicle_opts *o,
                     btw_vehicle *v) {
  mass3 *m = btw_calloc(ctx, 1, sizeof *m);
  if (!m) return BTW_ENOMEM;
  v->impl = m;
  int rc = veh_read_params(ctx, vt, veh_mass3_params, P_COUNT, m->p);
  if (rc) return rc;
  veh_warn_unknown(ctx, vt, veh_mass3_params, P_COUNT);
  if ((rc = veh_store_alloc(ctx, &m->st, 3, 1, 1))) return rc;
  static const char *const names[3] = {"mass.x", "mass.y", "mass.z"};
  for (int i = 0; i < 3; i++) {
    m->st.M[i * 3 + i] = m->p[P_MASS];
    m->st.out_maps[i * 3 + i] = 1;
    m->st.dof_names[i] = names[i];
  }
  m->st.fg[2] = -m->p[P_MASS] * VEH_G;
  btw_wheel *wh = &m->st.wheels[0];
  wh->x = 0, wh->y = 0;
  wh->dof[0] = 0, wh->dof[1] = 1, wh->dof[2] = 2;
  wh->n_patch = 1;
  wh->patch_dx[0] = 0;
  m->st.outputs[0] = (btw_vehicle_output){"body", m->st.out_maps};
  v->n_dof = 3, v->n_wheels = 1, v->n_out = 1;
  v->M = m->st.M, v->C = m->st.C, v->K = m->st.K, v->f_gravity = m->st.fg;
  v->wheels = m->st.wheels, v->outputs = m->st.outputs, v->dof_names = m->st.dof_names;
  for (int i = 0; i < 6; i++) v->body_dof[i] = i < 3 ? i : -1;
  v->mass = m->p[P_MASS];
  v->frontal_area = m->p[P_AREA];
  v->h_aero = m->p[P_HCG];
  if (o->spath && m->p[P_SP_ON] != 0)
    return veh_draw_spath(ctx, vt, o, m->p[P_SP_AMIN], m->p[P_SP_AMAX], m->p[P_SP_LMIN],
                          m->p[P_SP_LMAX], v);
  return 0;
}
