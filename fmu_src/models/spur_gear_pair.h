/*
 * spur_gear_pair.h -- SpurGearPair: a dimensional, torque-driven spur gear
 * pair (eq. 15 of the paper) for drivetrain co-simulation.
 *
 *   I1 w1' = tau_1 - r_b1 F,   I2 w2' = r_b2 F - tau_2
 *   F = c_h (x' ) + k(phi_1) f(x; b'),   x = r_b1 phi_1 - r_b2 phi_2 - e(phi_1)
 *   k = k_m [1 + sum_i s_i cos(i z1 phi_1 + psi_i)],  e = e_a cos(z1 phi_1 + psi_e)
 *   c_h = 2 xi sqrt(k_m m_e),  m_e = I1 I2 / (I1 r_b2^2 + I2 r_b1^2)
 *   b' = backlash/2 - Delta_b1(dT)/2   (eq. 6 with the module in m)
 *
 * Mesh stiffness and transmission error follow the pinion angle (mesh phase
 * z1 phi_1), so they follow a speed that changes in time.
 */
#ifndef GEARFMU_SPUR_GEAR_PAIR_H
#define GEARFMU_SPUR_GEAR_PAIR_H

#include "model.h"

enum {
    SGP_I_1 = 0, SGP_I_2, SGP_MODULE, SGP_Z1, SGP_Z2, SGP_ALPHA, SGP_HA, SGP_K_M,
    SGP_S_1, SGP_S_2, SGP_S_3, SGP_S_4, SGP_S_5,
    SGP_PSI_1, SGP_PSI_2, SGP_PSI_3, SGP_PSI_4, SGP_PSI_5,
    SGP_XI, SGP_BACKLASH, SGP_E_A, SGP_PSI_E, SGP_GAMMA, SGP_MU,
    SGP_W_1_0, SGP_W_2_0, SGP_DTE_0, SGP_RTOL, SGP_ATOL, SGP_X_MAX,
    SGP_TAU_1, SGP_TAU_2, SGP_DT,
    SGP_PHI_1, SGP_W_1, SGP_PHI_2, SGP_W_2, SGP_DTE, SGP_F_MESH, SGP_CONTACT, SGP_P_LOSS,
    SGP_B_EFF, SGP_DELTA_B, SGP_K_MESH, SGP_N_STEPS, SGP_N_EVENTS,
    SGP_MAX_STEPS,
    SGP_N_VARS
};

#endif /* GEARFMU_SPUR_GEAR_PAIR_H */
