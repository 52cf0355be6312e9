/*
 * bench_direct.c -- the model and integrator called directly, without the FMI
 * layer. Benchmark baseline only (gearfmu.bench): same sources and flags as the
 * FMU binary, so the ratio FMU/direct measures the cost of FMI and fmpy.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

#if defined(__GNUC__)
#define BENCH_EXPORT __attribute__((visibility("default")))
#else
#define BENCH_EXPORT
#endif

static long find(const gf_model *m, const char *name)
{
    for (size_t i = 0; i < m->n_vars; ++i)
        if (strcmp(m->vars[i].name, name) == 0) return (long)i;
    return -1;
}

/* One run: start values, param = value, dT, the tangents parameter (if the model has one and tangents >= 0);
 * `transient` periods in one step, then `record` one by one. Returns the largest Lyapunov exponent over the
 * recording in *lle (NaN without tangent vectors), 0 on success. */
static int one_run(const gf_model *m, gf_data *d, long ip, double value, long idt, double dT, int tangents,
                   int transient, int record, double *lle)
{
    const long iw = gf_find_role(m, GF_ROLE_FREQUENCY, 0), il = gf_find_role(m, GF_ROLE_EXPONENT, 0);
    char text[512];
    gf_msg msg = { text, sizeof text };
    if (iw < 0 || il < 0) return 1;
    memset(d->val, 0, (m->n_vars + m->n_y + m->n_d) * sizeof(double)); /* val | y | d are one block */
    for (size_t i = 0; i < m->n_vars; ++i) d->val[i] = m->vars[i].start;
    d->val[ip] = value;
    d->val[idt] = dT;
    const long itan = gf_find_role(m, GF_ROLE_TANGENTS, 0);
    if (itan >= 0 && tangents >= 0) d->val[itan] = tangents;
    d->time = 0.0;
    if (m->prepare && m->prepare(d, &msg) != GF_OK) return 3;
    if (m->init_state) m->init_state(d);
    const double T = 2.0 * 3.14159265358979323846 / d->val[iw];
    if (m->do_step(d, transient * T, &msg) != GF_OK) return 4;
    m->outputs(d);
    const double l0 = d->val[il];
    for (int j = 1; j <= record; ++j) {
        if (m->do_step(d, (transient + j) * T, &msg) != GF_OK) return 4;
        m->outputs(d);
    }
    *lle = (d->val[il] - l0) / (record * T);
    return 0;
}

/* Sweep parameter `param` over n values (at temperature rise dT, with `tangents`, -1: the model's default);
 * each run integrates `transient` forcing periods in one step, then `record` periods one by one. Writes the
 * largest Lyapunov exponent of each run into lle. Returns 0 on success. */
BENCH_EXPORT int gf_bench_sweep(const char *param, const double *values, int n, double dT, int tangents,
                                int transient, int record, double *lle)
{
    const gf_model *m = gf_model_definition();
    const long ip = find(m, param), idt = gf_find_role(m, GF_ROLE_TEMPERATURE, 0);
    if (ip < 0 || idt < 0) return 1;
    double *buf = calloc(m->n_vars + m->n_y + m->n_d, sizeof(double));
    void *work = m->work_size ? calloc(1, m->work_size) : NULL;
    int rc = (!buf || (m->work_size && !work)) ? 2 : 0;
    gf_data d = { buf, buf + m->n_vars, buf + m->n_vars + m->n_y, 0.0, work };
    for (int k = 0; k < n && rc == 0; ++k)
        rc = one_run(m, &d, ip, values[k], idt, dT, tangents, transient, record, lle + k);
    free(work);
    free(buf);
    return rc;
}
