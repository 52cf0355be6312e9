/* model.c -- helpers over a model's variable table. See model.h. */
#include "model.h"

#include <math.h>

int gf_check_range(const gf_variable *v, double value, gf_msg *msg)
{
    const char *unit = v->unit ? v->unit : "";
    const char *sep = v->unit ? " " : "";
    const int low = (v->flags & GF_MIN_EXCL) ? !(value > v->min) : !(value >= v->min);
    const int high = (v->flags & GF_MAX_EXCL) ? !(value < v->max) : !(value <= v->max);
    if (!low && !high) return GF_OK;
    const double bound = low ? v->min : v->max;
    const char *rel = low ? ((v->flags & GF_MIN_EXCL) ? ">" : ">=") : ((v->flags & GF_MAX_EXCL) ? "<" : "<=");
    return gf_msg_set(msg, GF_ERROR, "%s = %g%s%s is invalid: it must be %s %g%s%s (%s)", v->name, value, sep,
                      unit, rel, bound, sep, unit, v->description);
}

int gf_check_sign_code(const char *what, double d, gf_msg *msg)
{
    if (d == -1.0 || d == 0.0 || d == 1.0) return GF_OK;
    return gf_msg_set(msg, GF_ERROR, "%s = %g is invalid: it must be -1, 0 or 1", what, d);
}

int gf_check_counter(const char *what, double d, gf_msg *msg)
{
    if (d >= 0.0 && d <= 0x1p53 && d == floor(d)) return GF_OK;
    return gf_msg_set(msg, GF_ERROR, "%s = %g is invalid: it must be a whole number in [0, 2^53]", what, d);
}

int gf_check_nonnegative(const char *what, double d, int strict, gf_msg *msg)
{
    if (strict ? d > 0.0 : d >= 0.0) return GF_OK;
    return gf_msg_set(msg, GF_ERROR, "%s = %g is invalid: it must be %s 0", what, d, strict ? ">" : ">=");
}

int gf_check_contact_state(double region, const double *stats, double unbounded, double b_eff, gf_msg *msg)
{
    int rc = gf_check_sign_code("contact region", region, msg);
    if (rc == GF_OK) rc = gf_check_nonnegative("step size", stats[0], 0, msg);
    if (rc == GF_OK) rc = gf_check_counter("n_steps", stats[1], msg);
    if (rc == GF_OK) rc = gf_check_counter("rejected steps", stats[2], msg);
    if (rc == GF_OK) rc = gf_check_counter("n_events", stats[3], msg);
    if (rc == GF_OK && unbounded != 0.0 && unbounded != 1.0)
        rc = gf_msg_set(msg, GF_ERROR, "unbounded flag = %g is invalid: it must be 0 or 1", unbounded);
    if (rc == GF_OK) rc = gf_check_nonnegative("b_eff", b_eff, 0, msg);
    return rc;
}

long gf_find_role(const gf_model *m, unsigned role, size_t k)
{
    for (size_t i = 0; i < m->n_vars; ++i) {
        if ((m->vars[i].flags & role) && k-- == 0) return (long)i;
    }
    return -1;
}
