/* tools/fuzz/fuzz_mps.c - libFuzzer target: the MPS reader, free and fixed. */
#include <stdlib.h>
#include "mvg/mps.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);
int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    mvg_mps m;
    char err[256];
    if (mvg_mps_parse((const char *)data, size, "fuzz", MVG_MPS_FREE, &m, err, sizeof err) == MVG_OK)
        mvg_mps_free(&m);
    if (mvg_mps_parse((const char *)data, size, "fuzz", MVG_MPS_FIXED, &m, err, sizeof err) == MVG_OK)
        mvg_mps_free(&m);
    return 0;
}
