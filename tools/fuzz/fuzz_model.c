/* tools/fuzz/fuzz_model.c - libFuzzer target: the model JSON reader. */
#include <stdlib.h>
#include "mvg/model_io.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);
int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    mvg_model m;
    char err[256];
    if (mvg_model_parse_json((const char *)data, size, "fuzz", &m, err, sizeof err) == MVG_OK)
        mvg_model_free(&m);
    return 0;
}
