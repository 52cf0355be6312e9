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

#include "gear_mesh.h" /* GF_MESH_PARAMETERS, in the variable list */
#include "model.h"

/* The variables in value-reference order, written once as ENTRY(name in the enum, table entry): the enum
 * and the table are both expanded from it, so they cannot disagree; a variable added later goes at the end
 * (earlier value references stay). */
#define SGP_VARIABLES(ENTRY)                                                                                            \
    ENTRY(I_1, PAR("I_1", R, 0.0015, "kg.m2", NULL, "Moment of inertia of the pinion (driving gear)", POS))             \
    ENTRY(I_2, PAR("I_2", R, 0.025, "kg.m2", NULL, "Moment of inertia of the wheel (driven gear)", POS))                \
    GF_MESH_PARAMETERS(ENTRY)                                                                                           \
    ENTRY(W_1_0, PAR("w_1_0", R, 0.0, "rad/s", NULL, "Initial pinion speed", FREE))                                     \
    ENTRY(W_2_0, PAR("w_2_0", R, 0.0, "rad/s", NULL, "Initial wheel speed", FREE))                                      \
    ENTRY(DTE_0, PAR("dte_0", R, 0.0, "m", "mm", "Initial dynamic transmission error", FREE))                           \
    ENTRY(RTOL, PAR("rtol", R, 1e-9, NULL, NULL, "Relative tolerance of the internal DOP853 integrator", 1e-15, 1.0,    \
        GF_MAX_EXCL))                                                                                                   \
    ENTRY(ATOL, PAR("atol", R, 1e-12, NULL, NULL,                                                                       \
        "Absolute tolerance (angles in rad, speeds in rad/s, q in 0.1 mm)", POS))                                       \
    ENTRY(X_MAX, PAR("x_max", R, 0.01, "m", "mm", "Bound on |q|: beyond it doStep returns fmi2Discard", POS))           \
    ENTRY(TAU_1, INP("tau_1", 20.0, "N.m", "Driving torque on the pinion", 0))                                          \
    ENTRY(TAU_2, INP("tau_2", 0.0, "N.m", "Load torque on the wheel", 0))                                               \
    ENTRY(DT, INP("dT", 0.0, "K", "Gear temperature rise", GF_ROLE_TEMPERATURE))                                        \
    ENTRY(PHI_1, OUT("phi_1", R, GF_CONTINUOUS, "rad", "Pinion rotation angle", 0))                                     \
    ENTRY(W_1, OUT("w_1", R, GF_CONTINUOUS, "rad/s", "Pinion speed", 0))                                                \
    ENTRY(PHI_2, OUT("phi_2", R, GF_CONTINUOUS, "rad", "Wheel rotation angle", 0))                                      \
    ENTRY(W_2, OUT("w_2", R, GF_CONTINUOUS, "rad/s", "Wheel speed", 0))                                                 \
    ENTRY(DTE, OUT("dte", R, GF_CONTINUOUS, "m", "Dynamic transmission error x = r_b1 phi_1 - r_b2 phi_2 - e", 0))      \
    ENTRY(F_MESH, OUT("F_mesh", R, GF_CONTINUOUS, "N", "Mesh force (elastic + damping) on the line of action",          \
        GF_ROLE_FORCE))                                                                                                 \
    ENTRY(CONTACT, OUT("contact", I, GF_DISCRETE, NULL, "Contact: +1 drive side, 0 separated, -1 back side",            \
        GF_ROLE_CONTACT))                                                                                               \
    ENTRY(P_LOSS, OUT("P_loss", R, GF_CONTINUOUS, "W", "Mesh power loss mu |F_el| (|w_1| + |w_2|) s_mean", 0))          \
    ENTRY(B_EFF, OUT("b_eff", R, GF_CONTINUOUS, "m", "Effective half backlash b' = backlash/2 - Delta_b1/2",            \
        GF_ROLE_CLEARANCE))                                                                                             \
    ENTRY(DELTA_B, OUT("delta_b", R, GF_CONTINUOUS, "m", "Thermal reduction of backlash Delta_b1 (eq. 6)", 0))          \
    ENTRY(K_MESH, OUT("k_mesh", R, GF_CONTINUOUS, "N/m", "Current mesh stiffness k(phi_1)", 0))                         \
    ENTRY(N_STEPS, OUT("n_steps", R, GF_DISCRETE, NULL, "Accepted integrator steps since the start", GF_CS_ONLY))                \
    ENTRY(N_EVENTS, OUT("n_events", R, GF_DISCRETE, NULL, "Located contact switchings since the start", GF_CS_ONLY))             \
    ENTRY(MAX_STEPS, { "max_steps_per_call", I, GF_PARAMETER, GF_TUNABLE, MAX_STEPS_DEFAULT, NULL, NULL,                \
        "Work limit of one doStep: integrator steps (accepted and rejected) beyond which it stops and returns "         \
        "fmi2Discard at the time reached (fmi2LastSuccessfulTime)", 1.0, 2147483647.0, 0 })                           \
    ENTRY(DER_W_1, LOC("der(w_1)", "rad/s2", "Pinion acceleration (tau_1 - r_b1 F) / I_1"))                            \
    ENTRY(DER_W_2, LOC("der(w_2)", "rad/s2", "Wheel acceleration (r_b2 F - tau_2) / I_2"))                             \
    ENTRY(GAP_DRIVE, LOC("gap_drive", "m", "Event indicator x - b': zero where the drive flanks meet or part"))        \
    ENTRY(GAP_BACK, LOC("gap_back", "m", "Event indicator x + b': zero where the back flanks meet or part"))        \
    GF_MESH_TEMPERATURES(ENTRY)

#define SGP_VARIABLES_ENUM(id, ...) SGP_##id,
enum { SGP_VARIABLES(SGP_VARIABLES_ENUM) SGP_N_VARS };
/* The variables of releases 1.1.0 to 1.3.0 (before the Model Exchange variables): their states restore. */
#define SGP_N_VARS_1_3 SGP_DER_W_1
/* The variables of releases 1.4.0 and 1.5.0 (before the split temperatures): their states restore. */
#define SGP_N_VARS_1_5 SGP_SPLIT
#undef SGP_VARIABLES_ENUM

#endif /* GEARFMU_SPUR_GEAR_PAIR_H */
