/* src/core/status.c - status names and messages, build info. */
#include "mvg/core.h"

size_t mvg_build_real_size(void) { return sizeof(mvg_real); }

static const char *const status_msg[MVG_STATUS_COUNT_] = {
    "success",
    "invalid argument (NULL pointer, bad dimension or non-finite input)",
    "workspace arena too small",
    "matrix is singular to working precision",
    "matrix is not positive definite",
    "degenerate geometric configuration",
    "no convergence within the iteration limit",
    "problem is infeasible",
    "problem is unbounded",
    "stopped by a user callback",
    "a user callback returned a non-finite value",
    "input/output error",
    "malformed input file",
    "not supported in this build",
};

static const char *const status_nm[MVG_STATUS_COUNT_] = {
    "MVG_OK", "MVG_EINVAL", "MVG_ENOMEM", "MVG_ESINGULAR", "MVG_ENOTPD",
    "MVG_EDEGENERATE", "MVG_ENOCONV", "MVG_EINFEASIBLE", "MVG_EUNBOUNDED",
    "MVG_ECALLBACK", "MVG_ENONFINITE", "MVG_EIO", "MVG_EPARSE",
    "MVG_EUNSUPPORTED",
};

const char *mvg_strerror(mvg_status s)
{
    if ((unsigned)s >= (unsigned)MVG_STATUS_COUNT_) return "unknown status";
    return status_msg[s];
}

const char *mvg_status_name(mvg_status s)
{
    if ((unsigned)s >= (unsigned)MVG_STATUS_COUNT_) return "MVG_UNKNOWN";
    return status_nm[s];
}
