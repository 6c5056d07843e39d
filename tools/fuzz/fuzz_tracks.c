/* tools/fuzz/fuzz_tracks.c - libFuzzer target: the mvg track reader. */
#include <stdlib.h>
#include "mvg/tracks_io.h"
#include "fuzz_util.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);
int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char path[64], err[256];
    mvg_tracks t;
    snprintf(path, sizeof path, "/tmp/mvg_fuzz_%d.tracks", (int)getpid());
    if (fuzz_write(path, data, size)) return 0;
    if (mvg_tracks_read(path, &t, err, sizeof err) == MVG_OK) mvg_tracks_free(&t);
    return 0;
}
