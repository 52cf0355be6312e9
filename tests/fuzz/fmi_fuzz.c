/*
 * fmi_fuzz.c -- libFuzzer harness for one gearfmu model (linked with its sources, see tests/fuzz/README.md),
 * through its FMI 2.0 layer or, built with GF_FUZZ_FMI3, its FMI 3.0 layer (fmi_api.h); built with GF_FUZZ_ME
 * (FMI 2.0, a model with a Model Exchange interface), through a Model Exchange instance and its calls.
 *
 * Each input is a program: its bytes choose FMI calls (set/get of any value reference, the
 * initialization calls, doStep with chosen or arbitrary communication points and step sizes, reset,
 * terminate, FMU state get/set/free, serialization round trips, and mutated or crafted state blobs
 * with a recomputed checksum), and their arguments (interesting doubles or raw bit patterns).
 * Built with -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all, so that any memory error,
 * leak or undefined behaviour stops the run. Oracles checked here (abort() on violation):
 *
 *  1. a rejected call changes nothing but the FMI state: the instance's serialized state is the same bytes
 *     after a call that returned API_ERROR, except its state code, which is the error state's;
 *  2. after an OK doStep the FMU time (fmi2LastSuccessfulTime) is exactly cp + h;
 *  3. a state restored from its own serialization continues bit-identically (the same doStep after restoring
 *     the live snapshot and after restoring its deserialized copy gives the same status and the same bytes);
 *  4. no logged message is empty, and no call returns API_ERROR or API_DISCARD without one;
 *  5. restoring the state taken before a refused call recovers it: OK, and the same bytes as before;
 *  6. (Model Exchange, GF_FUZZ_ME) continuous states set with OK read back bit for bit.
 *
 * The work per input is capped so that every model runs thousands of inputs a second under the sanitizers:
 * max_steps_per_call is held at or below FUZZ_MAX_STEPS (re-clamped before every call, since a restored blob may
 * carry any value) and at most FUZZ_OPS calls make one program.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi_api.h" /* FMI 2.0 calls, or FMI 3.0 with GF_FUZZ_FMI3 */
#include "fmu_state.h"
#include "model.h"

#define FUZZ_MAX_STEPS 4.0
#define FUZZ_OPS 32
#define STATE_CODE_OFFSET 68 /* fmu_state.h: the FMI state code in a blob */
#define STATE_ERROR 16u      /* instance.h: GF_STATE_ERROR */
#define FIRST_DOUBLE 76u      /* fmu_state.h: time, start, stop, last time, then the values */

typedef struct {
    const uint8_t *p;
    size_t n;
} input;

static unsigned messages_in_call;
static char last_message[512]; /* shown when an oracle fails */

static void note_message(const char *message)
{
    if (!message || !message[0]) {
        fprintf(stderr, "oracle 4: empty log message\n");
        abort();
    }
    ++messages_in_call;
    snprintf(last_message, sizeof last_message, "%s", message);
}

static uint8_t byte(input *in)
{
    if (in->n == 0) return 0;
    --in->n;
    return *in->p++;
}

static uint32_t u32(input *in)
{
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= (uint32_t)byte(in) << (8 * i);
    return v;
}

static double real(input *in)
{
    static const double table[] = { 0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-12, 1e-300, 1e300, DBL_MAX, -DBL_MAX,
                                    DBL_MIN, 5e-324, 6.283185307179586, 50.0, 265.0, 1e9, -1e9, 0.1, 1e-6 };
    const uint8_t sel = byte(in);
    if (sel < 200) return table[sel % (sizeof table / sizeof table[0])];
    if (sel < 210) return (sel & 1 ? NAN : INFINITY) * (sel & 2 ? -1.0 : 1.0);
    const uint64_t lo = u32(in);
    const uint64_t bits = lo | ((uint64_t)u32(in) << 32);
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

/* ---- the instance and its observable state ------------------------------------------------ */

typedef struct {
    api_instance c;
    const gf_model *m;
    long max_steps_vr;
    double time; /* the master's idea of the communication point */
    void *saved[3];
    void *snap; /* the state slot of snapshot_bytes (freed with the instance) */
    unsigned char *a, *b; /* scratch blobs */
    size_t blob_size;
} fuzz_ctx;

/* Serialize the live instance into buf (fmi2GetFMUstate into the harness's own slot, reused, then serialize it). */
static int snapshot_bytes(fuzz_ctx *f, unsigned char *buf)
{
    size_t n = 0;
    if (api_get_state(f->c, &f->snap) != API_OK) return 0;
    return api_state_size(f->c, f->snap, &n) == API_OK && n == f->blob_size
           && api_serialize(f->c, f->snap, (unsigned char *)buf, n) == API_OK;
}

static void check_status(int st, const char *what)
{
    if ((st == API_ERROR || st == API_DISCARD) && messages_in_call == 0) {
        fprintf(stderr, "oracle 4: %s returned %d without a message\n", what, (int)st);
        abort();
    }
}

/* Oracle 1 around a call: after API_ERROR the same bytes but the state code, which is the error state's (the
 * checksum, which covers the code, is skipped too). */
static void expect_unchanged(fuzz_ctx *f, int have_before, int st, const char *what)
{
    if (st != API_ERROR || !have_before) return;
    if (!snapshot_bytes(f, f->b)) return;
    if (f->b[STATE_CODE_OFFSET] != STATE_ERROR) {
        fprintf(stderr, "oracle 1: %s returned API_ERROR but left state code %u, not the error state\n", what,
                (unsigned)f->b[STATE_CODE_OFFSET]);
        abort();
    }
    for (size_t i = 0; i + 4 < f->blob_size; ++i) {
        if (i >= STATE_CODE_OFFSET && i < STATE_CODE_OFFSET + 4) continue;
        if (f->a[i] == f->b[i]) continue;
        fprintf(stderr, "oracle 1: %s returned API_ERROR but changed the instance (first at byte %zu)\n", what, i);
        abort();
    }
}

/* Oracle 5: the state taken before a refused call (its bytes in f->a) restores, giving those bytes back. */
static void recover(fuzz_ctx *f)
{
    void *s = NULL;
    const int rc_d = api_deserialize(f->c, (const unsigned char *)f->a, f->blob_size, &s);
    const int rc_s = rc_d == API_OK ? api_set_state(f->c, s) : API_ERROR;
    const int got = rc_s == API_OK && snapshot_bytes(f, f->b);
    size_t at = 0;
    while (got && at < f->blob_size && f->a[at] == f->b[at]) ++at;
    if (!got || (f->a[STATE_CODE_OFFSET] != 32u && at < f->blob_size)) {
        fprintf(stderr, "oracle 5: the state taken before a refused call does not restore it (deserialize %d, set "
                "%d, first different byte %zu of %zu): %s\n", rc_d, rc_s, at, f->blob_size, last_message);
        abort();
    }
    api_free_state(f->c, &s);
}

/* Hold the work limit at FUZZ_MAX_STEPS (where the state lets it be set). */
static void clamp_work(fuzz_ctx *f)
{
    if (f->max_steps_vr < 0) return;
    const unsigned vr = (unsigned)f->max_steps_vr;
    int v = 0;
    if (api_get_integer(f->c, &vr, 1, &v) != API_OK || v <= (int)FUZZ_MAX_STEPS) return;
    const int lim = (int)FUZZ_MAX_STEPS;
    if (api_set_integer(f->c, &vr, 1, &lim) != API_OK) recover(f);
}

/* ---- operations ------------------------------------------------------------------------------ */

static int op_set(fuzz_ctx *f, input *in)
{
    const unsigned vr = (unsigned)(byte(in) % (f->m->n_vars + 2)); /* some invalid */
    const uint8_t kind = byte(in) % 3;
    if (kind == 0) {
        const double v = real(in);
        return api_set_real(f->c, &vr, 1, &v);
    }
    if (kind == 1) {
        int v = (int)u32(in);
        if ((long)vr == f->max_steps_vr && (v < 1 || v > (int)FUZZ_MAX_STEPS)) v = (int)FUZZ_MAX_STEPS;
        return api_set_integer(f->c, &vr, 1, &v);
    }
    const int v = (int)(byte(in) % 3);
    return api_set_boolean(f->c, &vr, 1, &v);
}

static void op_get(fuzz_ctx *f, input *in)
{
    const unsigned vr = (unsigned)(byte(in) % (f->m->n_vars + 2));
    double r;
    int i;
    int b;
    check_status(api_get_real(f->c, &vr, 1, &r), "fmi2GetReal");
    messages_in_call = 0;
    check_status(api_get_integer(f->c, &vr, 1, &i), "fmi2GetInteger");
    messages_in_call = 0;
    check_status(api_get_boolean(f->c, &vr, 1, &b), "fmi2GetBoolean");
}

static double step_size(input *in)
{
    const uint8_t sel = byte(in);
    if (sel < 128) return 0.05 * (double)(1 + sel % 40); /* ordinary steps, up to 2 */
    if (sel < 192) return ldexp(1.0, (int)(sel % 64) - 40); /* tiny to large powers of two */
    return real(in);
}

/* doStep, with oracles 1 and 2. */
static int op_step(fuzz_ctx *f, input *in, int have_before)
{
    const uint8_t how = byte(in);
    double cp = f->time;
    if (how >= 240) cp = real(in);                    /* an arbitrary communication point */
    else if (how >= 224) cp = nextafter(cp, INFINITY); /* off by one ulp: must be accepted */
    const double h = step_size(in);
    const int st = api_do_step(f->c, cp, h, 1);
    if (st == API_OK) {
        double t = NAN;
        if (api_last_time(f->c, &t) != API_OK || t != cp + h) {
            fprintf(stderr, "oracle 2: doStep(%.17g, %.17g) OK but the time is %.17g\n", cp, h, t);
            abort();
        }
        f->time = cp + h;
    } else if (st == API_DISCARD) {
        double t = NAN;
        if (api_last_time(f->c, &t) == API_OK) f->time = t;
    }
    expect_unchanged(f, have_before, st, "fmi2DoStep");
    return st;
}

/* Oracle 3's comparison: the doStep from the restored copy (status s2) against the first (s1, got1 bytes). */
static void compare_restored(fuzz_ctx *f, double t0, double h, int s1, int got1)
{
    const int s2 = api_do_step(f->c, t0, h, 0);
    const int got2 = snapshot_bytes(f, f->b);
    if (s1 == s2 && got1 == got2 && !(got1 && memcmp(f->a, f->b, f->blob_size) != 0)) return;
    fprintf(stderr, "oracle 3: doStep(%.17g, %.17g) from a restored serialization differs (status %d/%d",
            t0, h, (int)s1, (int)s2);
    for (size_t i = 0; got1 && got2 && i < f->blob_size; ++i)
        if (f->a[i] != f->b[i]) { fprintf(stderr, ", first at byte %zu", i); break; }
    fprintf(stderr, ")\n");
    abort();
}

/* Oracle 3: the same doStep from a live snapshot and from its deserialized copy. */
static void op_round_trip(fuzz_ctx *f, input *in)
{
    void *live = NULL, *copy = NULL;
    size_t n = 0;
    if (api_get_state(f->c, &live) != API_OK) return;
    if (api_state_size(f->c, live, &n) != API_OK || n != f->blob_size
        || api_serialize(f->c, live, (unsigned char *)f->a, n) != API_OK
        || api_deserialize(f->c, (const unsigned char *)f->a, n, &copy) != API_OK) {
        fprintf(stderr, "oracle 3: the instance's own state does not serialize and deserialize: %s\n",
                last_message);
        abort();
    }
    const double t0 = f->time, h = step_size(in);
    /* both runs start from a restored state (restoring one taken after a discarded step returns to step mode) */
    if (api_set_state(f->c, live) != API_OK && f->a[STATE_CODE_OFFSET] != STATE_ERROR) {
        fprintf(stderr, "oracle 3: the instance's own live state was refused by fmi2SetFMUstate: %s\n", last_message);
        abort();
    }
    const int s1 = api_do_step(f->c, t0, h, 0);
    const int got1 = snapshot_bytes(f, f->a);
    const int restored = api_set_state(f->c, copy) == API_OK;
    if (!restored && f->a[STATE_CODE_OFFSET] != STATE_ERROR) {
        fprintf(stderr, "oracle 3: a state's own serialization was refused by fmi2SetFMUstate\n");
        abort();
    }
    if (restored) compare_restored(f, t0, h, s1, got1);
    api_set_state(f->c, live);
    f->time = t0;
    api_free_state(f->c, &live);
    api_free_state(f->c, &copy);
}

/* A mutated (random bytes) or crafted (one double rewritten, checksum recomputed) blob. */
static int op_blob(fuzz_ctx *f, input *in, int have_before)
{
    if (!have_before) return API_OK;
    memcpy(f->b, f->a, f->blob_size);
    const uint8_t how = byte(in);
    if (how & 1) { /* crafted: one double (a time, a value, a state component) rewritten */
        const size_t k = (size_t)u32(in) % ((f->blob_size - 4u - FIRST_DOUBLE) / 8u);
        const double v = real(in);
        memcpy(f->b + FIRST_DOUBLE + 8u * k, &v, sizeof v); /* the blob is little-endian, as this host */
    } else {
        for (int i = 0, m = 1 + byte(in) % 4; i < m; ++i) {
            const size_t at = u32(in) % f->blob_size;
            f->b[at] ^= (unsigned char)(1u + byte(in));
        }
    }
    if (how & 2) {
        const uint32_t h = gf_state_checksum(f->b, f->blob_size - 4u);
        for (int i = 0; i < 4; ++i) f->b[f->blob_size - 4u + (size_t)i] = (unsigned char)(h >> (8 * i));
    }
    void *s = NULL;
    messages_in_call = 0;
    int st = api_deserialize(f->c, (const unsigned char *)f->b, f->blob_size, &s);
    check_status(st, "fmi2DeSerializeFMUstate");
    expect_unchanged(f, have_before, st, "fmi2DeSerializeFMUstate");
    if (st != API_OK) return st;
    messages_in_call = 0;
    st = api_set_state(f->c, s);
    check_status(st, "fmi2SetFMUstate");
    expect_unchanged(f, have_before, st, "fmi2SetFMUstate");
    if (st == API_OK) {
        double t = 0.0;
        if (api_last_time(f->c, &t) == API_OK) f->time = t;
    }
    api_free_state(f->c, &s);
    return st;
}

static int op_saved(fuzz_ctx *f, input *in)
{
    const uint8_t sel = byte(in);
    void **slot = &f->saved[sel % 3];
    const uint8_t what = (uint8_t)(sel / 3) % 3;
    if (what == 0) return api_get_state(f->c, slot);
    if (what == 1) return api_free_state(f->c, slot);
    if (!*slot) return API_OK;
    const int st = api_set_state(f->c, *slot);
    double t = 0.0;
    if (st == API_OK && api_last_time(f->c, &t) == API_OK) f->time = t;
    return st;
}

/* fmi2SetRealInputDerivatives of any value reference, order -1 .. 2, any value. */
static int op_derivative(fuzz_ctx *f, input *in)
{
    const unsigned vr = (unsigned)(byte(in) % (f->m->n_vars + 2));
    const int order = (int)(byte(in) % 4) - 1;
    return api_input_derivative(f->c, vr, order, real(in));
}

static const char *lifecycle_name[6] = { "fmi2SetupExperiment", "fmi2EnterInitializationMode",
                                         "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "status" };

static int op_lifecycle(fuzz_ctx *f, input *in, const char **what)
{
    const uint8_t which = byte(in) % 6;
    *what = lifecycle_name[which];
    switch (which) {
    case 0: {
        const double start = (byte(in) & 1) ? real(in) : 0.0; /* read in this order (one statement each) */
        const int has_stop = (int)(byte(in) & 1);
        const double stop = has_stop ? real(in) : 0.0;
        const int has_tol = (int)(byte(in) & 1);
        const double tol = real(in);
        const int st = api_setup(f->c, has_tol, tol, start, has_stop, stop);
        if (st == API_OK) f->time = start;
        return st;
    }
    case 1: return api_enter(f->c);
    case 2: return api_exit(f->c);
    case 3: return api_terminate(f->c);
    case 4: {
        const int st = api_reset(f->c);
        if (st == API_OK) {
            f->time = 0.0;
            if (f->max_steps_vr >= 0) {
                const unsigned vr = (unsigned)f->max_steps_vr;
                const int lim = (int)FUZZ_MAX_STEPS;
                api_set_integer(f->c, &vr, 1, &lim);
            }
        }
        return st;
    }
    default: {
        double r;
        int b;
        api_last_time(f->c, &r);
        return api_terminated(f->c, &b);
    }
    }
}

#ifdef GF_FUZZ_ME
static const char *me_name[9] = { "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives",
                                  "fmi2GetEventIndicators", "fmi2EnterEventMode", "fmi2NewDiscreteStates",
                                  "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep",
                                  "fmi2GetDirectionalDerivative" };

/* The continuous states just set read back bit for bit (oracle 6). */
static void expect_states(fuzz_ctx *f, const double *x, size_t n)
{
    double back[8];
    if (api_me_get_states(f->c, back, n) != API_OK) return; /* a state where reading is refused */
    if (memcmp(back, x, n * sizeof(double)) != 0) {
        fprintf(stderr, "oracle 6: continuous states set with OK read back differently\n");
        abort();
    }
}

/* One Model Exchange call with fuzzed arguments (sizes right or wrong, any value references). */
static int op_me(fuzz_ctx *f, input *in, const char **what)
{
    const uint8_t which = byte(in) % 9;
    const size_t n = (byte(in) & 7) == 0 ? (size_t)(byte(in) % 4) : f->m->n_x; /* mostly the right size */
    double x[8] = { 0 };
    *what = me_name[which];
    switch (which) {
    case 0: return api_me_set_time(f->c, real(in));
    case 1: {
        for (size_t i = 0; i < n && i < 8; ++i) x[i] = real(in);
        const int st = api_me_set_states(f->c, x, n);
        if (st == API_OK && n == f->m->n_x) expect_states(f, x, n);
        return st;
    }
    case 2: return api_me_derivatives(f->c, x, n);
    case 3: return (byte(in) & 1) ? api_me_indicators(f->c, x, f->m->n_z) : api_me_nominals(f->c, x, n);
    case 4: return api_me_enter_event(f->c);
    case 5: return api_me_update(f->c);
    case 6: return api_me_enter_continuous(f->c);
    case 7: return api_me_completed(f->c);
    default: {
        const unsigned u = (unsigned)(byte(in) % (f->m->n_vars + 2)), k = (unsigned)(byte(in) % (f->m->n_vars + 2));
        const double seed = real(in);
        double out = 0.0;
        return api_me_directional(f->c, &u, 1, &k, 1, &seed, &out);
    }
    }
}
#endif

/* FMU states, input derivatives and the lifecycle calls. */
static int op_other(fuzz_ctx *f, input *in, const char **what)
{
    const uint8_t sel = byte(in);
    if (sel & 1) {
        *what = "FMU state";
        return op_saved(f, in);
    }
    if (sel >= 0xF8) {
        *what = "fmi2SetRealInputDerivatives";
        return op_derivative(f, in);
    }
    return op_lifecycle(f, in, what);
}

static int run_op(fuzz_ctx *f, input *in)
{
    const uint8_t op = byte(in) % 8;
    clamp_work(f);
    const int have_before = snapshot_bytes(f, f->a);
    messages_in_call = 0;
    int st = API_OK;
    const char *what = "op";
    switch (op) {
    case 0: case 1: st = op_set(f, in); what = "fmi2Set*"; break;
    case 2: op_get(f, in); return API_OK;
#ifdef GF_FUZZ_ME
    case 3: st = op_step(f, in, have_before); return have_before ? st : API_OK; /* refused: no doStep in ME */
    case 4: st = op_me(f, in, &what); break;
#else
    case 3: case 4: st = op_step(f, in, have_before); return have_before ? st : API_OK;
#endif
    case 5: op_round_trip(f, in); return API_OK;
    case 6: st = op_blob(f, in, have_before); return have_before ? st : API_OK;
    default: st = op_other(f, in, &what); break;
    }
    check_status(st, what);
    expect_unchanged(f, have_before, st, what);
    return have_before ? st : API_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_ctx f;
    memset(&f, 0, sizeof f);
    f.m = gf_model_definition();
    f.c = api_instantiate(f.m->guid);
    if (!f.c) abort();
    f.max_steps_vr = -1;
    for (size_t i = 0; i < f.m->n_vars; ++i)
        if (strcmp(f.m->vars[i].name, "max_steps_per_call") == 0) f.max_steps_vr = (long)i;
    if (f.max_steps_vr >= 0) {
        const unsigned vr = (unsigned)f.max_steps_vr;
        const int lim = (int)FUZZ_MAX_STEPS;
        api_set_integer(f.c, &vr, 1, &lim);
    }
    void *s = NULL;
    api_get_state(f.c, &s);
    api_state_size(f.c, s, &f.blob_size);
    api_free_state(f.c, &s);
    f.a = malloc(f.blob_size);
    f.b = malloc(f.blob_size);
    if (!f.a || !f.b) abort();
    input in = { data, size };
    for (int k = 0; k < FUZZ_OPS && in.n > 0; ++k)
        if (run_op(&f, &in) == API_ERROR && (byte(&in) & 1)) recover(&f); /* half go on from before */
    /* states the input never freed are freed by fmi2FreeInstance (LeakSanitizer checks it) */
    api_free(f.c);
    free(f.a);
    free(f.b);
    return 0;
}
