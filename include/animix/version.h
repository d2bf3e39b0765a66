/* animix/version.h - library version, compile time and run time.
 *
 * AMX_VERSION_NUMBER = major * 10000 + minor * 100 + patch.
 * amx_version() returns the number the linked library was built with, so a
 * program can compare it with the header it was compiled against.
 * Thread-safe; no allocation. */
#ifndef AMX_VERSION_H
#define AMX_VERSION_H

#include "api.h"

#define AMX_VERSION_MAJOR 0
#define AMX_VERSION_MINOR 1
#define AMX_VERSION_PATCH 0
#define AMX_VERSION_NUMBER (AMX_VERSION_MAJOR * 10000 + AMX_VERSION_MINOR * 100 + AMX_VERSION_PATCH)
#define AMX_VERSION_STRING "0.1.0"

#ifdef __cplusplus
extern "C" {
#endif

/* The linked library's AMX_VERSION_NUMBER. */
AMX_API unsigned amx_version(void);

/* The linked library's AMX_VERSION_STRING (static storage). */
AMX_API const char *amx_version_string(void);

#ifdef __cplusplus
}
#endif

#endif /* AMX_VERSION_H */
