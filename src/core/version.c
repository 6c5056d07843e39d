/* src/core/version.c - mvg_version(), mvg_version_real() and the object the
 * link-time precision guard of mvg/version.h refers to. */
#include "mvg/core.h"
#include "mvg/version.h"

/* Defined for this library's precision only: a program compiled with the
 * other choice of MVG_REAL_FLOAT references the other name and fails to
 * link. */
const char MVG__ABI_SYM = 1;

const char *mvg_version(int *major, int *minor, int *patch)
{
    if (major) *major = MVG_VERSION_MAJOR;
    if (minor) *minor = MVG_VERSION_MINOR;
    if (patch) *patch = MVG_VERSION_PATCH;
    return MVG_VERSION_STRING;
}

const char *mvg_version_real(void)
{
#ifdef MVG_REAL_FLOAT
    return "float";
#else
    return "double";
#endif
}
