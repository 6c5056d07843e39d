/* tools/fuzz/fuzz_bal.c - libFuzzer target: the BAL reader. */
#include <stdlib.h>
#include "mvg/bal_io.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);
int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64];
    mvg_bal b;
    snprintf(path, sizeof path, "/tmp/mvg_fuzz_%d.bal", (int)getpid());
    if (fuzz_write(path, data, size)) return 0;
    if (mvg_bal_read(path, &b) == MVG_OK) mvg_bal_free(&b);
    return 0;
}
