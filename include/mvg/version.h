/* mvg/version.h - the library's version, in one place.
 *
 * MVG_VERSION_MAJOR/MINOR/PATCH are the version of the headers;
 * mvg_version() returns the library's as "MAJOR.MINOR.PATCH" (a static
 * string, never NULL), so a program can compare the two. */
#ifndef MVG_VERSION_H
#define MVG_VERSION_H
#ifdef __cplusplus
extern "C" {
#endif

#define MVG_VERSION_MAJOR 0
#define MVG_VERSION_MINOR 1
#define MVG_VERSION_PATCH 0

const char *mvg_version(void);

#ifdef __cplusplus
}
#endif
#endif
