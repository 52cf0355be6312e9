/*
 * fmu_state.h -- portable, versioned byte encoding of an instance's state
 * for fmi2SerializeFMUstate / fmi2DeSerializeFMUstate.
 *
 * Layout (all integers little-endian, doubles as IEEE-754 binary64 bit
 * patterns, little-endian; no pointers):
 *   0   8  magic "GEARFMU\0"
 *   8   4  format version (GF_STATE_VERSION)
 *  12   4  total size in bytes
 *  16  40  model GUID, NUL padded
 *  56   4  n_vars, 4 n_y, 4 n_d, 4 FMI state, 4 flags (bit 0: stop time defined,
 *          bit 1: terminated)
 *  76   8  time, 8 start time, 8 stop time, 8 last successful time
 * 108  8*(n_vars + n_y + n_d)  values, continuous state, discrete state
 *  ..   4  FNV-1a checksum of every byte before it
 */
#ifndef GEARFMU_FMU_STATE_H
#define GEARFMU_FMU_STATE_H

#include <stddef.h>
#include <stdint.h>

#include "gf_common.h"

#define GF_STATE_VERSION 2u
#define GF_STATE_GUID_LEN 40

/* An earlier release of a model, whose blobs an FMU may meet: its GUID and version, and whether a blob it
 * wrote restores here (`change` NULL) or what changed that makes it not restore. */
typedef struct {
    const char *guid, *version;
    const char *change; /* NULL: its states restore in this version; else why they do not */
    uint32_t n_vars;    /* its number of variables where fewer (the later ones were appended and are restored
                           at their start values: computed variables, recomputed when the state is set); 0: the
                           same as this version's */
} gf_release;

typedef struct {
    const char *guid;
    const char *model_name, *version;   /* for messages about blobs of other releases */
    const gf_release *releases;         /* earlier releases of this model, n_releases of them */
    size_t n_releases;
    uint32_t n_vars, n_y, n_d;
    uint32_t fmi_state;
    uint32_t stop_defined; /* flags: bit 0 stop time defined, bit 1 terminated */
    double time, start_time, stop_time, last_time;
    double *val, *y, *d;  /* arrays of n_vars, n_y, n_d (a blob of a release with fewer variables fills the
                             first ones of val and leaves the rest as the caller set them) */
    /* Values that may be NaN (an output not computed under the instance's settings; recomputed from the state
     * when the state is set): nan_ok(nan_ctx, i) is nonzero for such a variable i. NULL: none may. */
    int (*nan_ok)(const void *nan_ctx, uint32_t i);
    const void *nan_ctx;
} gf_state_view;

/* The FNV-1a checksum a blob ends with, of its first n bytes (tools that craft blobs recompute it). */
uint32_t gf_state_checksum(const unsigned char *p, size_t n);

/* Bytes needed to encode a state with these sizes. */
size_t gf_state_size(uint32_t n_vars, uint32_t n_y, uint32_t n_d);

/* Encode into buf (size >= gf_state_size). */
int gf_state_encode(const gf_state_view *s, unsigned char *buf, size_t size, gf_msg *msg);

/* Decode and validate: the sizes and guid in `s` are what the caller expects;
 * the arrays in `s` receive the values. A blob of an earlier release listed in
 * `s->releases` restores when its change is NULL and is refused, naming both
 * versions, otherwise. Any mismatch, truncation, corruption or non-finite value
 * gives GF_ERROR and leaves the outputs unspecified. */
int gf_state_decode(gf_state_view *s, const unsigned char *buf, size_t size, gf_msg *msg);

#endif /* GEARFMU_FMU_STATE_H */
