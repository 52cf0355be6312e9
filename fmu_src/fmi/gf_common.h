/* gf_common.h -- status codes and the message buffer shared by the FMI layer,
 * the models and the integrator. */
#ifndef GEARFMU_COMMON_H
#define GEARFMU_COMMON_H

#include <stddef.h>

/* Status codes of model and integrator calls. GF_INCOMPLETE: the call stopped
 * early at its work limit (max_steps_per_call) with a valid state at the time
 * reached; the caller may continue from there (the FMI layer answers
 * fmi2Discard without asking the master to terminate). */
enum { GF_OK = 0, GF_DISCARD = 1, GF_ERROR = 2, GF_INCOMPLETE = 3 };

/* A message buffer that callees write their diagnostics into. */
typedef struct {
    char *text;
    size_t size;
} gf_msg;

/* Write a formatted message into msg (truncating); returns `code`. */
int gf_msg_set(gf_msg *msg, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif /* GEARFMU_COMMON_H */
