/*
 * strobe.c -- the master side's recording loop, in C (not part of any FMU).
 *
 * gearfmu.fmu.Sampler drives an FMU instance (loaded and instantiated by
 * fmpy) through `count` doSteps of one size, reading fixed Real and Integer
 * variables after each. At a few hundred thousand forcing periods per second
 * the FMU's work per step is about a microsecond, as much as one Python ctypes
 * call; so the loop runs here and calls the FMU through its own FMI 2.0
 * functions (addresses taken from the FMU's binary), exactly the calls a
 * Python loop would make, without the interpreter between them.
 */
#include <stddef.h>

#include "fmi2FunctionTypes.h"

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
