/* gf_common.c -- see gf_common.h. */
#include "gf_common.h"

#include <stdarg.h>
#include <stdio.h>

int gf_msg_set(gf_msg *msg, int code, const char *fmt, ...)
{
    if (msg && msg->text && msg->size) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg->text, msg->size, fmt, ap);
        va_end(ap);
    }
    return code;
}
