/* SPDX-License-Identifier: BSD-3-Clause */
/* Status names and texts (status.def), handle messages and the library
 * version. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "../internal.h"

#define EPI__STR2(x) #x
#define EPI__STR(x) EPI__STR2(x)

int epi_version_number(void) { return EPI_VERSION_NUMBER; }

const char *epi_version_string(void)
{
    return EPI__STR(EPI_VERSION_MAJOR) "." EPI__STR(EPI_VERSION_MINOR) "." EPI__STR(EPI_VERSION_PATCH);
}

const char *epi_status_message(epi_status s)
{
    switch (s) {
#define EPI_STATUS(code, message) \
    case code: return message;
#include "status.def"
#undef EPI_STATUS
    default: return "unknown status";
    }
}

const char *epi_status_name(epi_status s)
{
    switch (s) {
#define EPI_STATUS(code, message) \
    case code: return #code;
#include "status.def"
#undef EPI_STATUS
    default: return s > 0 ? "EPI_W_UNKNOWN" : "EPI_E_UNKNOWN";
    }
}

epi_status epi__fail(epi__msg *msg, epi_status code, const char *fmt, ...)
{
    if (msg != NULL) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg->text, sizeof msg->text, fmt, ap);
        va_end(ap);
    }
    return code;
}

void epi__msg_clear(epi__msg *msg)
{
    if (msg != NULL)
        msg->text[0] = '\0';
}
