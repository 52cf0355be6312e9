/* gf_common.h -- status codes and the message buffer shared by every part of the C sources: the FMI layer,
 * the models, the physics and the integrators (the bottom folder, common/: it includes nothing of the others). */
#ifndef GEARFMU_COMMON_H
#define GEARFMU_COMMON_H

#include <stddef.h>

/* printf-style format checking. mingw-w64 builds use the C99 printf of its ANSI stdio
 * (-D__USE_MINGW_ANSI_STDIO=1, as gearfmu's win64 build sets; msvcrt's printf knows no %zu),
 * whose format archetype is gnu_printf. */
#if defined(__MINGW32__) && defined(__USE_MINGW_ANSI_STDIO) && __USE_MINGW_ANSI_STDIO
#define GF_PRINTF(fmt, args) __attribute__((format(gnu_printf, fmt, args)))
#elif defined(__GNUC__)
#define GF_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define GF_PRINTF(fmt, args)
#endif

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
int gf_msg_set(gf_msg *msg, int code, const char *fmt, ...) GF_PRINTF(3, 4);

#endif /* GEARFMU_COMMON_H */
