/*
 * spur_gear_mesh_coupling.h -- SpurGearMeshCoupling: the mesh of SpurGearPair without its inertias,
 * for shafts, motors and loads that carry their own (angles and speeds in, reaction torques out).
 *
 *   x = r_b1 phi_1 - r_b2 phi_2 - e(phi_1),  F = c_h x' + k(phi_1) f(x; b')       (gear_mesh.h)
 *   tau_1 = -r_b1 F,  tau_2 = +r_b2 F                (torques on the pinion and wheel shafts)
 *
 * Over a communication step [t, t + h] every input is extrapolated linearly from its value at t with its
 * order-1 derivative (fmi2SetRealInputDerivatives, canInterpolateInputs): phi_i(s) = phi_i + phi_i' s,
 * w_i(s) = w_i + w_i' s, dT(s) = dT + dT' s. Unless set, an angle's derivative is its speed w_i and the
 * other derivatives are zero; derivatives hold for the next doStep only. (The angles stay linear even
 * when a speed derivative is given: that keeps the spring part of the coupling with step-averaged
 * torques and exact-step shafts free of energy drift, and the speed derivative makes the damping force
 * second-order accurate; scenarios/mesh_coupling.py measures both.) F(s) is continuous
 * with kinks where the teeth meet or part (|x| = b'); these are located by bisection and F is
 * integrated piece by piece with 5-point Gauss-Legendre. tau_1, tau_2, F_mesh and P_loss are the
 * averages over the last step (before the first: their values at the inputs), so the angular impulse
 * each shaft receives over a step is exactly the one the mesh force gave. dte, contact, k_mesh, b_eff and
 * delta_b are instantaneous, at the latest value of each input (set since the last step, or extrapolated
 * to its end).
 *
 * I_1 and I_2 only set the damping coefficient c_h = 2 xi sqrt(k_m m_e), as in SpurGearPair.
 */
#ifndef GEARFMU_SPUR_GEAR_MESH_COUPLING_H
#define GEARFMU_SPUR_GEAR_MESH_COUPLING_H

#include "model.h"

enum {
    SMC_I_1 = 0, SMC_I_2, SMC_MODULE, SMC_Z1, SMC_Z2, SMC_ALPHA, SMC_HA, SMC_K_M,
    SMC_S_1, SMC_S_2, SMC_S_3, SMC_S_4, SMC_S_5,
    SMC_PSI_1, SMC_PSI_2, SMC_PSI_3, SMC_PSI_4, SMC_PSI_5,
    SMC_XI, SMC_BACKLASH, SMC_E_A, SMC_PSI_E, SMC_GAMMA, SMC_MU, SMC_MAX_STEPS,
    SMC_PHI_1, SMC_W_1, SMC_PHI_2, SMC_W_2, SMC_DT,
    SMC_TAU_1, SMC_TAU_2, SMC_F_MESH, SMC_P_LOSS, SMC_DTE, SMC_CONTACT, SMC_B_EFF, SMC_DELTA_B, SMC_K_MESH,
    SMC_N_PIECES, SMC_N_EVENTS,
    SMC_N_VARS
};

#endif /* GEARFMU_SPUR_GEAR_MESH_COUPLING_H */
