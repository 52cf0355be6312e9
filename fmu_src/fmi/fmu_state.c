/* fmu_state.c -- see fmu_state.h. */
#include "fmu_state.h"

#include <math.h>
#include <string.h>

static const unsigned char MAGIC[8] = { 'G', 'E', 'A', 'R', 'F', 'M', 'U', 0 };
#define HEADER_SIZE 108u

static void put_u32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; ++i) p[i] = (unsigned char)(v >> (8 * i));
}

static uint32_t get_u32(const unsigned char *p)
{
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= (uint32_t)p[i] << (8 * i);
    return v;
}

static void put_f64(unsigned char *p, double x)
{
    uint64_t v;
    memcpy(&v, &x, sizeof v);
    for (int i = 0; i < 8; ++i) p[i] = (unsigned char)(v >> (8 * i));
}

static double get_f64(const unsigned char *p)
{
    uint64_t v = 0;
    double x;
    for (int i = 0; i < 8; ++i) v |= (uint64_t)p[i] << (8 * i);
    memcpy(&x, &v, sizeof x);
    return x;
}

uint32_t gf_state_checksum(const unsigned char *p, size_t n)
{
    uint32_t h = 2166136261u;
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 16777619u;
    }
    return h;
}

size_t gf_state_size(uint32_t n_vars, uint32_t n_y, uint32_t n_d)
{
    return HEADER_SIZE + 8u * ((size_t)n_vars + n_y + n_d) + 4u;
}

int gf_state_encode(const gf_state_view *s, unsigned char *buf, size_t size, gf_msg *msg)
{
    const size_t need = gf_state_size(s->n_vars, s->n_y, s->n_d);
    if (size < need)
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state needs %zu bytes, buffer has %zu", need, size);
    memset(buf, 0, need);
    memcpy(buf, MAGIC, 8);
    put_u32(buf + 8, GF_STATE_VERSION);
    put_u32(buf + 12, (uint32_t)need);
    strncpy((char *)buf + 16, s->guid, GF_STATE_GUID_LEN - 1);
    put_u32(buf + 56, s->n_vars);
    put_u32(buf + 60, s->n_y);
    put_u32(buf + 64, s->n_d);
    put_u32(buf + 68, s->fmi_state);
    put_u32(buf + 72, s->stop_defined);
    put_f64(buf + 76, s->time);
    put_f64(buf + 84, s->start_time);
    put_f64(buf + 92, s->stop_time);
    put_f64(buf + 100, s->last_time);
    unsigned char *p = buf + HEADER_SIZE;
    for (uint32_t i = 0; i < s->n_vars; ++i, p += 8) put_f64(p, s->val[i]);
    for (uint32_t i = 0; i < s->n_y; ++i, p += 8) put_f64(p, s->y[i]);
    for (uint32_t i = 0; i < s->n_d; ++i, p += 8) put_f64(p, s->d[i]);
    put_u32(p, gf_state_checksum(buf, need - 4));
    return GF_OK;
}

/* A blob of another GUID: GF_OK where it is an earlier release of this model whose states restore here; *n_vars
 * becomes the number of variables its blobs hold. */
static int check_release(const gf_state_view *s, const char *guid, uint32_t *n_vars, gf_msg *msg)
{
    for (size_t i = 0; i < s->n_releases; ++i) {
        const gf_release *r = &s->releases[i];
        if (strncmp(guid, r->guid, GF_STATE_GUID_LEN - 1) != 0) continue;
        if (r->change)
            return gf_msg_set(msg, GF_ERROR,
                              "serialized FMU state was saved by %s %s; this FMU is %s %s, which cannot restore "
                              "it: %s", s->model_name, r->version, s->model_name, s->version, r->change);
        if (r->n_vars != 0 && r->n_vars < s->n_vars) *n_vars = r->n_vars;
        return GF_OK;
    }
    return gf_msg_set(msg, GF_ERROR, "serialized FMU state belongs to model %s, not %s (%s %s)", guid, s->guid,
                      s->model_name, s->version);
}

/* Magic, version, size, GUID, array sizes and checksum of a blob for s; *n_vars: the variables the blob holds
 * (this model's, or fewer for an earlier release). */
static int check_header(const gf_state_view *s, const unsigned char *buf, size_t size, uint32_t *n_vars,
                        gf_msg *msg)
{
    if (!buf) return gf_msg_set(msg, GF_ERROR, "serialized FMU state is NULL");
    if (size < HEADER_SIZE + 4u)
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state truncated: %zu bytes, a header needs %u",
                          size, HEADER_SIZE + 4u);
    if (memcmp(buf, MAGIC, 8) != 0)
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state is not a gearfmu state (bad magic)");
    const uint32_t version = get_u32(buf + 8);
    if (version != GF_STATE_VERSION)
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state has format version %u, this FMU reads %u",
                          version, GF_STATE_VERSION);
    char guid[GF_STATE_GUID_LEN];
    memcpy(guid, buf + 16, GF_STATE_GUID_LEN);
    guid[GF_STATE_GUID_LEN - 1] = 0;
    *n_vars = s->n_vars;
    if (strncmp(guid, s->guid, GF_STATE_GUID_LEN - 1) != 0 && check_release(s, guid, n_vars, msg) != GF_OK)
        return GF_ERROR;
    const size_t need = gf_state_size(*n_vars, s->n_y, s->n_d);
    const uint32_t declared = get_u32(buf + 12);
    if (declared != size || size != need)
        return gf_msg_set(msg, GF_ERROR,
                          "serialized FMU state has %zu bytes (header says %u), this model needs %zu: "
                          "truncated or from another model", size, declared, need);
    if (get_u32(buf + 56) != *n_vars || get_u32(buf + 60) != s->n_y || get_u32(buf + 64) != s->n_d)
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state has other array sizes than this model");
    if (get_u32(buf + need - 4) != gf_state_checksum(buf, need - 4))
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state is corrupted (checksum mismatch)");
    return GF_OK;
}

/* Index of the first non-finite value of a[0..n), or n. */
static uint32_t first_non_finite(const double *a, uint32_t n)
{
    uint32_t i = 0;
    while (i < n && isfinite(a[i])) ++i;
    return i;
}

static int check_finite(const gf_state_view *s, gf_msg *msg)
{
    uint32_t i;
    if (!isfinite(s->time) || !isfinite(s->start_time) || !isfinite(s->last_time) || isnan(s->stop_time))
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state holds a non-finite time");
    for (i = 0; i < s->n_vars; ++i)
        if (!isfinite(s->val[i]) && !(isnan(s->val[i]) && s->nan_ok && s->nan_ok(s->nan_ctx, i)))
            return gf_msg_set(msg, GF_ERROR, "serialized FMU state holds a non-finite value for variable %u", i);
    if ((i = first_non_finite(s->y, s->n_y)) < s->n_y)
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state holds a non-finite state component %u", i);
    if ((i = first_non_finite(s->d, s->n_d)) < s->n_d)
        return gf_msg_set(msg, GF_ERROR, "serialized FMU state holds a non-finite discrete state %u", i);
    return GF_OK;
}

int gf_state_decode(gf_state_view *s, const unsigned char *buf, size_t size, gf_msg *msg)
{
    uint32_t n_vars = s->n_vars;
    const int rc = check_header(s, buf, size, &n_vars, msg);
    if (rc != GF_OK) return rc;
    s->fmi_state = get_u32(buf + 68);
    s->stop_defined = get_u32(buf + 72);
    s->time = get_f64(buf + 76);
    s->start_time = get_f64(buf + 84);
    s->stop_time = get_f64(buf + 92);
    s->last_time = get_f64(buf + 100);
    const unsigned char *p = buf + HEADER_SIZE;
    for (uint32_t i = 0; i < n_vars; ++i, p += 8) s->val[i] = get_f64(p);
    for (uint32_t i = 0; i < s->n_y; ++i, p += 8) s->y[i] = get_f64(p);
    for (uint32_t i = 0; i < s->n_d; ++i, p += 8) s->d[i] = get_f64(p);
    return check_finite(s, msg);
}
