/*
 * spur_gear_mesh.h -- SpurGearMesh: the dimensionless spur-gear mesh of
 * eq. (27) of the paper with thermal backlash (eqs. 6-8):
 *
 *   x'' + 2 xi x' + k(t) f'(x) = F_m + F_h omega_h^2 sin(omega_h t + phi_h)
 *   k(t) = 1 + s cos(w t) + s2 cos(2 w t) + s3 cos(3 w t),   w = omega_h
 *   b'   = b - Delta_b1(dT) / (2 b_c)
 *
 * Two integrators: method = 0 (default) the semi-analytic one (exact linear
 * maps between contact switchings, semi_analytic.h), method = 1 DOP853 with
 * contact-event location (integrator.h), for cross-checks.
 *
 * Value references (the index in the variable table) are fixed here; variables
 * added later (method, then stm_*, x_lo, x_hi, max_steps_per_call, tangents) come last so that the earlier
 * ones keep theirs. There
 * is no `time` variable: FMI 2.0 makes the independent variable optional, and
 * masters get the time from fmi2GetRealStatus(fmi2LastSuccessfulTime).
 */
#ifndef GEARFMU_SPUR_GEAR_MESH_H
#define GEARFMU_SPUR_GEAR_MESH_H

#include "model.h"

enum {
    SGM_S = 0, SGM_S2, SGM_S3, SGM_XI, SGM_F_M, SGM_F_H, SGM_OMEGA_H, SGM_PHI_H,
    SGM_B, SGM_MODULE, SGM_Z1, SGM_Z2, SGM_ALPHA, SGM_GAMMA, SGM_B_C,
    SGM_X0, SGM_V0, SGM_RTOL, SGM_ATOL, SGM_X_MAX,
    SGM_DT,
    SGM_X, SGM_V, SGM_B_EFF, SGM_DELTA_B, SGM_MESH_FORCE, SGM_CONTACT,
    SGM_LYAP_SUM, SGM_LYAP_SUM2, SGM_N_STEPS, SGM_N_EVENTS,
    SGM_METHOD,
    SGM_STM_XX, SGM_STM_XV, SGM_STM_VX, SGM_STM_VV, SGM_X_LO, SGM_X_HI,
    SGM_MAX_STEPS,
    SGM_TANGENTS,
    SGM_N_VARS
};

#endif /* GEARFMU_SPUR_GEAR_MESH_H */
