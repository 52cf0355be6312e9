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
 * added later (method, then stm_*, x_lo, x_hi, max_steps_per_call, tangents, then the Model Exchange
 * variables der(v), gap_drive, gap_back, then the split temperatures) come last so that the earlier
 * ones keep theirs. There
 * is no `time` variable: FMI 2.0 makes the independent variable optional, and
 * masters get the time from fmi2GetRealStatus(fmi2LastSuccessfulTime).
 */
#ifndef GEARFMU_SPUR_GEAR_MESH_H
#define GEARFMU_SPUR_GEAR_MESH_H

#include "model.h"

/* The variables in value-reference order, written once: ENTRY(name in the enum, table entry in spur_gear_mesh.c's
 * PAR/OUT/DOUT notation). The enum below and the table are both expanded from it, so they cannot disagree;
 * a variable added later goes at the end (earlier value references stay). */
#define SGM_VARIABLES(ENTRY)                                                                                            \
    ENTRY(S, PAR("s", R, 0.1, NULL, NULL, "Time-varying stiffness coefficient k_a/k_m (first harmonic)", NONE,          \
        GF_ROLE_KEY))                                                                                                   \
    ENTRY(S2, PAR("s2", R, 0.0, NULL, NULL, "Second stiffness harmonic amplitude k_2/k_m", NONE, 0))                    \
    ENTRY(S3, PAR("s3", R, 0.0, NULL, NULL, "Third stiffness harmonic amplitude k_3/k_m", NONE, 0))                     \
    ENTRY(XI, PAR("xi", R, 0.05, NULL, NULL, "Mesh damping ratio", 0.0, INFINITY, GF_ROLE_KEY | GF_ROLE_DAMPING))                         \
    ENTRY(F_M, PAR("F_m", R, 0.1, NULL, NULL, "Dimensionless mean load", NONE, 0))                                      \
    ENTRY(F_H, PAR("F_h", R, 0.05, NULL, NULL, "Dimensionless transmission-error amplitude", NONE, 0))                  \
    ENTRY(OMEGA_H, PAR("omega_h", R, 1.0, NULL, NULL, "Dimensionless mesh frequency omega_h/omega_0", 0.0, INFINITY,    \
        GF_MIN_EXCL | GF_ROLE_FREQUENCY))                                                                               \
    ENTRY(PHI_H, PAR("phi_h", R, 0.0, "rad", "deg", "Phase of the error excitation relative to the stiffness", NONE,    \
        0))                                                                                                             \
    ENTRY(B, PAR("b", R, 0.5, NULL, NULL, "Dimensionless nominal half backlash (cold)", 0.0, INFINITY, 0))              \
    ENTRY(MODULE, PAR("module", R, 0.005, "m", "mm", "Gear module m", 0.0, INFINITY, GF_MIN_EXCL))                      \
    ENTRY(Z1, PAR("z1", I, 20.0, NULL, NULL, "Number of teeth of the driving gear", 1.0, INFINITY, 0))                  \
    ENTRY(Z2, PAR("z2", I, 40.0, NULL, NULL, "Number of teeth of the driven gear", 1.0, INFINITY, 0))                   \
    ENTRY(ALPHA, PAR("alpha", R, 0.3490658503988659, "rad", "deg", "Pressure angle", 0.0, M_PI / 2, GF_MIN_EXCL |       \
        GF_MAX_EXCL))                                                                                                   \
    ENTRY(GAMMA, PAR("gamma", R, 1.2e-5, "1/K", NULL, "Linear thermal expansion coefficient of the gears", 0.0,         \
        INFINITY, 0))                                                                                                   \
    ENTRY(B_C, PAR("b_c", R, 2e-4, "m", "mm", "Displacement length scale b_c (nominal backlash 2 b b_c)", 0.0,          \
        INFINITY, GF_MIN_EXCL))                                                                                         \
    ENTRY(X0, PAR("x0", R, 0.0, NULL, NULL, "Initial dimensionless transmission error", NONE,                           \
        GF_ROLE_INITIAL_STATE))                                                                                         \
    ENTRY(V0, PAR("v0", R, 0.0, NULL, NULL, "Initial dimensionless velocity", NONE, GF_ROLE_INITIAL_STATE))             \
    ENTRY(RTOL, PAR("rtol", R, 1e-9, NULL, NULL, "Relative tolerance of the DOP853 integrator (method = 1)", 1e-15,     \
        1.0, GF_MAX_EXCL))                                                                                              \
    ENTRY(ATOL, PAR("atol", R, 1e-12, NULL, NULL, "Absolute tolerance of the DOP853 integrator (method = 1)", 0.0,      \
        INFINITY, GF_MIN_EXCL) /* > 0: with atol = 0 a zero state component makes the error norm 0/0 */)                \
    ENTRY(X_MAX, PAR("x_max", R, 1e3, NULL, NULL,                                                                       \
        "Bound on |x|: beyond it doStep returns fmi2Discard (unbounded motion)", 0.0, INFINITY,                         \
        GF_MIN_EXCL))                                                                                                   \
    ENTRY(DT, { "dT", R, GF_INPUT, GF_CONTINUOUS, 50.0, "K", NULL, "Gear temperature rise Delta T_1", NONE,             \
        GF_ROLE_TEMPERATURE | GF_ROLE_KEY })                                                                            \
    ENTRY(X, OUT("x", R, "Dimensionless dynamic transmission error", NULL, GF_ROLE_STATE))                              \
    ENTRY(V, OUT("v", R, "Dimensionless velocity dx/dt", NULL, GF_ROLE_STATE))                                          \
    ENTRY(B_EFF, OUT("b_eff", R, "Effective dimensionless half backlash b' = b - Delta_b1/(2 b_c)", NULL,               \
        GF_ROLE_CLEARANCE))                                                                                             \
    ENTRY(DELTA_B, OUT("delta_b", R, "Thermal reduction of backlash Delta_b1 (eq. 6)", "m", 0))                         \
    ENTRY(MESH_FORCE, OUT("mesh_force", R, "Dimensionless elastic mesh force k(t) f'(x)", NULL, GF_ROLE_FORCE))         \
    ENTRY(CONTACT, DOUT("contact", I, "Contact: +1 drive side, 0 separated, -1 back side", GF_ROLE_CONTACT))            \
    ENTRY(LYAP_SUM, OUT("lyap_sum", R, "Accumulated ln stretch of the first tangent vector since the start" OFF_BELOW_1, \
        NULL, GF_ROLE_EXPONENT | GF_NAN_WHEN_OFF | GF_CS_ONLY))                                                                      \
    ENTRY(LYAP_SUM2, OUT("lyap_sum2", R, "Accumulated ln stretch of the second (Gram-Schmidt) tangent vector"           \
        OFF_BELOW_1, NULL, GF_ROLE_EXPONENT | GF_NAN_WHEN_OFF | GF_CS_ONLY))                                                         \
    ENTRY(N_STEPS, DOUT("n_steps", R,                                                                                   \
        "Accepted integrator steps (DOP853) or integrated sub-interval pieces (semi-analytic) "                         \
        "since the start", GF_CS_ONLY))                                                                                          \
    ENTRY(N_EVENTS, DOUT("n_events", R, "Located contact switchings since the start", GF_CS_ONLY))                               \
    ENTRY(METHOD, PAR("method", I, 0.0, NULL, NULL,                                                                     \
        "Integrator: 0 semi-analytic (exact linear maps between contact switchings), "                                  \
        "1 DOP853 with contact-event location", 0.0, 1.0, 0))                                                           \
    ENTRY(STM_XX, DOUT("stm_xx", R, "State-transition matrix of the last doStep: dx(end)/dx(start)" OFF_BELOW_2,        \
        GF_ROLE_STM | GF_NAN_WHEN_OFF | GF_CS_ONLY))                                                                                 \
    ENTRY(STM_XV, DOUT("stm_xv", R, "State-transition matrix of the last doStep: dx(end)/dv(start)" OFF_BELOW_2,        \
        GF_ROLE_STM | GF_NAN_WHEN_OFF | GF_CS_ONLY))                                                                                 \
    ENTRY(STM_VX, DOUT("stm_vx", R, "State-transition matrix of the last doStep: dv(end)/dx(start)" OFF_BELOW_2,        \
        GF_ROLE_STM | GF_NAN_WHEN_OFF | GF_CS_ONLY))                                                                                 \
    ENTRY(STM_VV, DOUT("stm_vv", R, "State-transition matrix of the last doStep: dv(end)/dv(start)" OFF_BELOW_2,        \
        GF_ROLE_STM | GF_NAN_WHEN_OFF | GF_CS_ONLY))                                                                                 \
    ENTRY(X_LO, DOUT("x_lo", R, "Smallest x over the last doStep (turning points located)" OFF_BELOW_2,                 \
        GF_ROLE_EXTREMES | GF_NAN_WHEN_OFF | GF_CS_ONLY))                                                                            \
    ENTRY(X_HI, DOUT("x_hi", R, "Largest x over the last doStep (turning points located)" OFF_BELOW_2,                  \
        GF_ROLE_EXTREMES | GF_NAN_WHEN_OFF | GF_CS_ONLY))                                                                            \
    ENTRY(MAX_STEPS, { "max_steps_per_call", I, GF_PARAMETER, GF_TUNABLE, MAX_STEPS_DEFAULT, NULL, NULL,                \
        "Work limit of one doStep: integrator steps (method = 1) or sub-interval pieces (method = 0) beyond "           \
        "which it stops and returns fmi2Discard at the time reached (fmi2LastSuccessfulTime)", 1.0,                     \
        2147483647.0, 0 })                                                                                              \
    ENTRY(TANGENTS, PAR("tangents", I, 2.0, NULL, NULL,                                                                 \
        "What is integrated beside x and v: 0 nothing, 1 the two Lyapunov tangent "                                     \
        "vectors (lyap_sum, lyap_sum2), 2 also the state-transition matrix and the extremes of x (stm_*, x_lo, "        \
        "x_hi); the outputs left out read NaN. With method = 0 x and v are the same bit for bit for every value; "      \
        "DOP853 (method = 1) controls its step by the integrated tangents too, so its steps differ", 0.0,               \
        2.0, GF_ROLE_TANGENTS))                                                                                         \
    ENTRY(DER_V, LOC("der(v)", "Acceleration dv/dt: F_m + F_h omega_h^2 sin(omega_h t + phi_h) - 2 xi v - k(t) f'(x)")) \
    ENTRY(GAP_DRIVE, LOC("gap_drive", "Event indicator x - b': zero where the drive flanks meet or part"))              \
    ENTRY(GAP_BACK, LOC("gap_back", "Event indicator x + b': zero where the back flanks meet or part"))              \
    ENTRY(SPLIT, PAR("split_temperatures", I, 0.0, NULL, NULL,                                                          \
        "0: both gears at dT with gamma, a housing that does not expand (eq. 6); 1: the pinion at dT with gamma, "      \
        "the wheel at dT_2 with gamma_2, the housing (centre distance) at dT_h with gamma_h", 0.0, 1.0, 0))             \
    ENTRY(GAMMA_2, PAR("gamma_2", R, 1.2e-5, "1/K", NULL,                                                               \
        "Linear thermal expansion coefficient of the wheel (split_temperatures = 1)", 0.0, INFINITY, 0))                \
    ENTRY(GAMMA_H, PAR("gamma_h", R, 1.2e-5, "1/K", NULL,                                                               \
        "Linear thermal expansion coefficient of the housing (split_temperatures = 1; aluminium about 2.3e-5)", 0.0,    \
        INFINITY, 0))                                                                                                   \
    ENTRY(DT_2, { "dT_2", R, GF_INPUT, GF_CONTINUOUS, 50.0, "K", NULL,                                                   \
        "Wheel temperature rise (split_temperatures = 1)", NONE, 0 })                                                   \
    ENTRY(DT_H, { "dT_h", R, GF_INPUT, GF_CONTINUOUS, 0.0, "K", NULL,                                                    \
        "Housing temperature rise: its expansion opens the centre distance (split_temperatures = 1)", NONE, 0 })

#define SGM_ENUM(id, ...) SGM_##id,
enum { SGM_VARIABLES(SGM_ENUM) SGM_N_VARS };
/* The variables of releases 2.1.0 to 2.2.0 (before the Model Exchange variables): their states restore. */
#define SGM_N_VARS_2_2 SGM_DER_V
/* The variables of release 2.3.0 (before the split temperatures): its states restore. */
#define SGM_N_VARS_2_3 SGM_SPLIT
#undef SGM_ENUM

#endif /* GEARFMU_SPUR_GEAR_MESH_H */
