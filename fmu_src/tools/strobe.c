/*
 * strobe.c -- the master side's recording loop, in C (not part of any FMU).
 *
 * gearfmu.fmi.fmu.Sampler drives an FMU instance (loaded and instantiated by
 * fmpy) through `count` doSteps of one size, reading fixed Real and Integer
 * variables after each. At a few hundred thousand forcing periods per second
 * the FMU's work per step is about a microsecond, as much as one Python ctypes
 * call; so the loop runs here and calls the FMU through its own FMI 2.0
 * functions (gf_strobe) or FMI 3.0 functions (gf_strobe3), addresses taken
 * from the FMU's binary: exactly the calls a Python loop would make, without
 * the interpreter between them.
 */
#include <stddef.h>

#include "fmi2FunctionTypes.h"
#include "fmi3FunctionTypes.h"

#if defined(_WIN32)
#define STROBE_EXPORT __declspec(dllexport)
#elif defined(__GNUC__)
#define STROBE_EXPORT __attribute__((visibility("default")))
#else
#define STROBE_EXPORT
#endif

/* From communication point t0, `count` doSteps of size `step` (the k-th at
 * t0 + k step, so that rounding never accumulates); after each, n_real Real
 * values into real[k * n_real ...] and n_int Integer values into
 * ints[k * n_int ...]. Returns the number of steps completed and read; on a
 * status above fmi2Warning stops, with that status in *status and in *which
 * 0 (doStep) or 1 (a get). */
STROBE_EXPORT int gf_strobe(fmi2DoStepTYPE *do_step, fmi2GetRealTYPE *get_real, fmi2GetIntegerTYPE *get_int,
                            fmi2Component comp, double t0, double step, int count,
                            const fmi2ValueReference *vr_real, size_t n_real, fmi2Real *real,
                            const fmi2ValueReference *vr_int, size_t n_int, fmi2Integer *ints,
                            int *status, int *which)
{
    *status = fmi2OK;
    *which = 0;
    for (int k = 0; k < count; ++k) {
        fmi2Status s = do_step(comp, t0 + k * step, step, fmi2True);
        if (s > fmi2Warning) {
            *status = (int)s;
            *which = 0;
            return k;
        }
        s = get_real(comp, vr_real, n_real, real + (size_t)k * n_real);
        if (s <= fmi2Warning && n_int > 0) s = get_int(comp, vr_int, n_int, ints + (size_t)k * n_int);
        if (s > fmi2Warning) {
            *status = (int)s;
            *which = 1;
            return k;
        }
    }
    return count;
}

/* gf_strobe for an FMI 3.0 instance: fmi3DoStep, fmi3GetFloat64, fmi3GetInt32. A doStep that asks to
 * terminate or returns early counts as a failed step with its status (fmi3Discard when it said OK), and
 * *last holds its lastSuccessfulTime. */
STROBE_EXPORT int gf_strobe3(fmi3DoStepTYPE *do_step, fmi3GetFloat64TYPE *get_real, fmi3GetInt32TYPE *get_int,
                             fmi3Instance inst, double t0, double step, int count,
                             const fmi3ValueReference *vr_real, size_t n_real, fmi3Float64 *real,
                             const fmi3ValueReference *vr_int, size_t n_int, fmi3Int32 *ints,
                             int *status, int *which, double *last)
{
    *status = fmi3OK;
    *which = 0;
    for (int k = 0; k < count; ++k) {
        fmi3Boolean event = fmi3False, terminate = fmi3False, early = fmi3False;
        fmi3Status s = do_step(inst, t0 + k * step, step, fmi3True, &event, &terminate, &early, last);
        if (s <= fmi3Warning && (terminate || early)) s = fmi3Discard;
        if (s > fmi3Warning) {
            *status = (int)s;
            *which = 0;
            return k;
        }
        s = get_real(inst, vr_real, n_real, real + (size_t)k * n_real, n_real);
        if (s <= fmi3Warning && n_int > 0) s = get_int(inst, vr_int, n_int, ints + (size_t)k * n_int, n_int);
        if (s > fmi3Warning) {
            *status = (int)s;
            *which = 1;
            return k;
        }
    }
    return count;
}
