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

long gf_find_role(const gf_model *m, unsigned role, size_t k)
{
    for (size_t i = 0; i < m->n_vars; ++i) {
        if ((m->vars[i].flags & role) && k-- == 0) return (long)i;
    }
    return -1;
}
