/*
 * fmi_run.c -- runs an FMU binary's default experiment through the FMI API and writes CSV to stdout.
 *
 * One program for every platform: built natively (dlopen) it runs the linux64 binary, built with mingw-w64
 * (LoadLibrary) it runs the win64 DLL under wine; tests/test_windows.py compares the two CSVs. Build with
 * -DGF_RUN_FMI3 for an FMI 3.0 binary.
 *
 * usage: fmi_run LIBRARY TOKEN START STOP STEP VR...
 *   TOKEN: the guid (FMI 2.0) or instantiationToken (FMI 3.0) of the model description;
 *   VR: value references of scalar Real / Float64 variables, written as columns after the time.
 * Exit status 0 on success; 1 with a message on stderr when a call fails.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE library;
static library open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(library lib, const char *name) { return (void *)(size_t)GetProcAddress(lib, name); }
static void close_library(library lib) { FreeLibrary(lib); }
#else
#include <dlfcn.h>
typedef void *library;
static library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(library lib, const char *name) { return dlsym(lib, name); }
static void close_library(library lib) { dlclose(lib); }
#endif

#define MAX_VR 256

static int fail(const char *what)
{
    fprintf(stderr, "fmi_run: %s failed\n", what);
    return 1;
}

/* Look up `name` into the function pointer at `fn` (copied bytewise: ISO C has no object-to-function cast). */
static int need(library lib, const char *name, void *fn)
{
    void *f = symbol(lib, name);
    if (!f) fprintf(stderr, "fmi_run: the library exports no %s\n", name);
    memcpy(fn, &f, sizeof f);
    return f != NULL;
}

static void print_row(double t, const double *y, size_t n)
{
    printf("%.17g", t);
    for (size_t i = 0; i < n; ++i) printf(",%.17g", y[i]);
    printf("\n");
}

#ifdef GF_RUN_FMI3
#include "fmi3FunctionTypes.h"

typedef struct {
    fmi3InstantiateCoSimulationTYPE *instantiate;
    fmi3EnterInitializationModeTYPE *enter;
    fmi3ExitInitializationModeTYPE *exit;
    fmi3DoStepTYPE *step;
    fmi3GetFloat64TYPE *get;
    fmi3TerminateTYPE *terminate;
    fmi3FreeInstanceTYPE *free;
} api;

static int bind_api(library lib, api *f)
{
    int found = need(lib, "fmi3InstantiateCoSimulation", &f->instantiate) +
                need(lib, "fmi3EnterInitializationMode", &f->enter) +
                need(lib, "fmi3ExitInitializationMode", &f->exit) + need(lib, "fmi3DoStep", &f->step) +
                need(lib, "fmi3GetFloat64", &f->get) + need(lib, "fmi3Terminate", &f->terminate) +
                need(lib, "fmi3FreeInstance", &f->free);
    return found == 7;
}

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message)
{
    (void)env;
    if (status != fmi3OK) fprintf(stderr, "[%d] %s: %s\n", (int)status, category, message);
}

/* The communication points t0 + k h (no accumulated sum), the outputs before each step and at the end. */
static int simulate(const api *f, fmi3Instance c, double t0, double t1, double h, const unsigned *vr, size_t n)
{
    double y[MAX_VR];
    long steps = (long)((t1 - t0) / h + 0.5);
    for (long k = 0;; ++k) {
        double t = t0 + (double)k * h;
        if (f->get(c, vr, n, y, n) > fmi3Warning) return fail("fmi3GetFloat64");
        print_row(t, y, n);
        if (k == steps) return 0;
        fmi3Boolean event = fmi3False, terminate = fmi3False, early = fmi3False;
        double last = t;
        if (f->step(c, t, t0 + (double)(k + 1) * h - t, fmi3True, &event, &terminate, &early, &last) > fmi3Warning)
            return fail("fmi3DoStep");
    }
}

static int run(library lib, const char *token, double t0, double t1, double h, const unsigned *vr, size_t n)
{
    api f;
    if (!bind_api(lib, &f)) return 1;
    fmi3Instance c = f.instantiate("run", token, NULL, fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0, NULL,
                                   log_message, NULL);
    if (!c) return fail("fmi3InstantiateCoSimulation");
    if (f.enter(c, fmi3False, 0.0, t0, fmi3True, t1) > fmi3Warning) return fail("fmi3EnterInitializationMode");
    if (f.exit(c) > fmi3Warning) return fail("fmi3ExitInitializationMode");
    if (simulate(&f, c, t0, t1, h, vr, n)) return 1;
    if (f.terminate(c) > fmi3Warning) return fail("fmi3Terminate");
    f.free(c);
    return 0;
}
#else
#include "fmi2FunctionTypes.h"

typedef struct {
    fmi2InstantiateTYPE *instantiate;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exit;
    fmi2DoStepTYPE *step;
    fmi2GetRealTYPE *get;
    fmi2TerminateTYPE *terminate;
    fmi2FreeInstanceTYPE *free;
} api;

static int bind_api(library lib, api *f)
{
    int found = need(lib, "fmi2Instantiate", &f->instantiate) + need(lib, "fmi2SetupExperiment", &f->setup) +
                need(lib, "fmi2EnterInitializationMode", &f->enter) +
                need(lib, "fmi2ExitInitializationMode", &f->exit) + need(lib, "fmi2DoStep", &f->step) +
                need(lib, "fmi2GetReal", &f->get) + need(lib, "fmi2Terminate", &f->terminate) +
                need(lib, "fmi2FreeInstance", &f->free);
    return found == 8;
}

static void log_message(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                        fmi2String message, ...)
{
    (void)env;
    if (status == fmi2OK) return;
    va_list ap;
    va_start(ap, message);
    fprintf(stderr, "[%d] %s %s: ", (int)status, name, category);
    vfprintf(stderr, message, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

/* The communication points t0 + k h (no accumulated sum), the outputs before each step and at the end. */
static int simulate(const api *f, fmi2Component c, double t0, double t1, double h, const unsigned *vr, size_t n)
{
    fmi2ValueReference refs[MAX_VR];
    for (size_t i = 0; i < n; ++i) refs[i] = vr[i];
    double y[MAX_VR];
    long steps = (long)((t1 - t0) / h + 0.5);
    for (long k = 0;; ++k) {
        double t = t0 + (double)k * h;
        if (f->get(c, refs, n, y) > fmi2Warning) return fail("fmi2GetReal");
        print_row(t, y, n);
        if (k == steps) return 0;
        if (f->step(c, t, t0 + (double)(k + 1) * h - t, fmi2True) > fmi2Warning) return fail("fmi2DoStep");
    }
}

static int run(library lib, const char *token, double t0, double t1, double h, const unsigned *vr, size_t n)
{
    api f;
    if (!bind_api(lib, &f)) return 1;
    fmi2CallbackFunctions cb = {log_message, calloc, free, NULL, NULL};
    fmi2Component c = f.instantiate("run", fmi2CoSimulation, token, "file:///", &cb, fmi2False, fmi2False);
    if (!c) return fail("fmi2Instantiate");
    if (f.setup(c, fmi2False, 0.0, t0, fmi2True, t1) > fmi2Warning) return fail("fmi2SetupExperiment");
    if (f.enter(c) > fmi2Warning) return fail("fmi2EnterInitializationMode");
    if (f.exit(c) > fmi2Warning) return fail("fmi2ExitInitializationMode");
    if (simulate(&f, c, t0, t1, h, vr, n)) return 1;
    if (f.terminate(c) > fmi2Warning) return fail("fmi2Terminate");
    f.free(c);
    return 0;
}
#endif

int main(int argc, char **argv)
{
    if (argc < 7 || argc - 6 > MAX_VR) {
        fprintf(stderr, "usage: fmi_run LIBRARY TOKEN START STOP STEP VR... (1 to %d value references)\n", MAX_VR);
        return 2;
    }
    library lib = open_library(argv[1]);
    if (!lib) {
        fprintf(stderr, "fmi_run: cannot load %s\n", argv[1]);
        return 1;
    }
    double t0 = atof(argv[3]), t1 = atof(argv[4]), h = atof(argv[5]);
    size_t n = (size_t)(argc - 6);
    unsigned vr[MAX_VR];
    for (size_t i = 0; i < n; ++i) vr[i] = (unsigned)strtoul(argv[6 + i], NULL, 10);
    int rc = run(lib, argv[2], t0, t1, h, vr, n);
    close_library(lib);
    return rc;
}
