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

#include "gear_mesh.h" /* GF_MESH_PARAMETERS, in the variable list */
#include "model.h"

/* The variables in value-reference order, written once as ENTRY(name in the enum, table entry): the enum
 * and the table are both expanded from it, so they cannot disagree; a variable added later goes at the end
 * (earlier value references stay). */
#define SMC_VARIABLES(ENTRY)                                                                                            \
    ENTRY(I_1, PAR("I_1", R, 0.0015, "kg.m2", NULL,                                                                     \
        "Pinion shaft inertia (only for the damping c_h = 2 xi sqrt(k_m m_e))", POS))                                   \
    ENTRY(I_2, PAR("I_2", R, 0.025, "kg.m2", NULL,                                                                      \
        "Wheel shaft inertia (only for the damping c_h = 2 xi sqrt(k_m m_e))", POS))                                    \
    GF_MESH_PARAMETERS(ENTRY)                                                                                           \
    ENTRY(MAX_STEPS, { "max_steps_per_call", I, GF_PARAMETER, GF_TUNABLE, MAX_PIECES_DEFAULT, NULL, NULL,               \
        "Work limit of one doStep: quadrature pieces; a step that needs more returns fmi2Discard without "              \
        "advancing (take a shorter step)", 1.0, 2147483647.0, 0 })                                                      \
    ENTRY(PHI_1, INP("phi_1", 0.0, "rad", "Pinion shaft angle", 0))                                                     \
    ENTRY(W_1, INP("w_1", 100.0, "rad/s", "Pinion shaft speed", 0))                                                     \
    ENTRY(PHI_2, INP("phi_2", -0.00118, "rad", "Wheel shaft angle", 0))                                                 \
    ENTRY(W_2, INP("w_2", 50.0, "rad/s", "Wheel shaft speed", 0))                                                       \
    ENTRY(DT, INP("dT", 0.0, "K", "Gear temperature rise", GF_ROLE_TEMPERATURE))                                        \
    ENTRY(TAU_1, OUT("tau_1", R, GF_CONTINUOUS, "N.m",                                                                  \
        "Mesh torque on the pinion shaft -r_b1 F, averaged over the last step", 0))                                     \
    ENTRY(TAU_2, OUT("tau_2", R, GF_CONTINUOUS, "N.m",                                                                  \
        "Mesh torque on the wheel shaft +r_b2 F, averaged over the last step", 0))                                      \
    ENTRY(F_MESH, OUT("F_mesh", R, GF_CONTINUOUS, "N",                                                                  \
        "Mesh force (elastic + damping) on the line of action, averaged over the " "last step",                         \
        GF_ROLE_FORCE))                                                                                                 \
    ENTRY(P_LOSS, OUT("P_loss", R, GF_CONTINUOUS, "W",                                                                  \
        "Mesh power loss mu |F_el| (|w_1| + |w_2|) s_mean, averaged over the last " "step", 0))                         \
    ENTRY(DTE, OUT("dte", R, GF_CONTINUOUS, "m", "Dynamic transmission error x = r_b1 phi_1 - r_b2 phi_2 - e", 0))      \
    ENTRY(CONTACT, OUT("contact", I, GF_DISCRETE, NULL, "Contact: +1 drive side, 0 separated, -1 back side",            \
        GF_ROLE_CONTACT))                                                                                               \
    ENTRY(B_EFF, OUT("b_eff", R, GF_CONTINUOUS, "m", "Effective half backlash b' = backlash/2 - Delta_b1/2",            \
        GF_ROLE_CLEARANCE))                                                                                             \
    ENTRY(DELTA_B, OUT("delta_b", R, GF_CONTINUOUS, "m", "Thermal reduction of backlash Delta_b1 (eq. 6)", 0))          \
    ENTRY(K_MESH, OUT("k_mesh", R, GF_CONTINUOUS, "N/m", "Current mesh stiffness k(phi_1)", 0))                         \
    ENTRY(N_PIECES, OUT("n_pieces", R, GF_DISCRETE, NULL, "Quadrature pieces integrated since the start", GF_CS_ONLY))           \
    ENTRY(N_EVENTS, OUT("n_events", R, GF_DISCRETE, NULL, "Located contact changes since the start", GF_CS_ONLY))     \
    ENTRY(GAP_DRIVE, LOC("gap_drive", "m", "Event indicator x - b': zero where the drive flanks meet or part"))        \
    ENTRY(GAP_BACK, LOC("gap_back", "m", "Event indicator x + b': zero where the back flanks meet or part"))        \
    GF_MESH_TEMPERATURES(ENTRY)

#define SMC_VARIABLES_ENUM(id, ...) SMC_##id,
enum { SMC_VARIABLES(SMC_VARIABLES_ENUM) SMC_N_VARS };
/* The variables of releases 1.0.0 and 1.1.0 (before the Model Exchange event indicators): their states restore. */
#define SMC_N_VARS_1_1 SMC_GAP_DRIVE
/* The variables of releases 1.2.0 and 1.3.0 (before the split temperatures): their states restore. */
#define SMC_N_VARS_1_3 SMC_SPLIT
#undef SMC_VARIABLES_ENUM

#endif /* GEARFMU_SPUR_GEAR_MESH_COUPLING_H */
