/* tools/fuzz/fuzz_util.h - write a fuzz input to a private temporary file
 * (the path-based readers take file names). */
#ifndef MVG_FUZZ_UTIL_H
#define MVG_FUZZ_UTIL_H
#include <stdio.h>
#include <unistd.h>

static int fuzz_write(const char *path, const unsigned char *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f) return 1;
    if (size && fwrite(data, 1, size, f) != size) { fclose(f); return 1; }
    return fclose(f) != 0;
}
#endif
