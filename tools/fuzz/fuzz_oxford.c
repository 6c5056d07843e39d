/* tools/fuzz/fuzz_oxford.c - libFuzzer target: the Oxford layout reader.
 * The input is split at the first NUL byte: the nview-corners file, then a
 * corner file shared by views 000..002. */
#include <stdlib.h>
#include <string.h>
#include "mvg/tracks_io.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);
int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[80], cpath[80], err[256];
    const unsigned char *nul = memchr(data, 0, size);
    size_t n1 = nul ? (size_t)(nul - data) : size;
    mvg_tracks t;
    int v;
    for (v = 0; v < 3; v++) {
        snprintf(cpath, sizeof cpath, "/tmp/mvg_fuzz_%d.%03d.corners", (int)getpid(), v);
        if (fuzz_write(cpath, nul ? nul + 1 : data, nul ? size - n1 - 1 : 0)) return 0;
    }
    snprintf(path, sizeof path, "/tmp/mvg_fuzz_%d.nview-corners", (int)getpid());
    if (fuzz_write(path, data, n1)) return 0;
    if (mvg_tracks_read_oxford(path, &t, err, sizeof err) == MVG_OK) mvg_tracks_free(&t);
    return 0;
}
