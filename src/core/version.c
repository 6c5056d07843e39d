/* src/core/version.c - mvg_version (mvg/version.h). */
#include "mvg/version.h"

#define MVG_STR2_(x) #x
#define MVG_STR_(x) MVG_STR2_(x)

const char *mvg_version(void)
{
    return MVG_STR_(MVG_VERSION_MAJOR) "." MVG_STR_(MVG_VERSION_MINOR) "." MVG_STR_(MVG_VERSION_PATCH);
}
