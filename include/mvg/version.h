/* mvg/version.h - the library's version (the one place it is written) and
 * the link-time guard against a header/library precision mismatch.
 *
 * The version follows semantic versioning: MAJOR changes when the ABI
 * changes (it is the shared library's soname, libmvg.so.MAJOR), MINOR when
 * functions are added, PATCH for fixes.  mvg.pc, the CMake package config,
 * the man page and wasm/package.json take it from here (the Makefile reads
 * the three lines below; tools/check_version.sh checks the copies).
 */
#ifndef MVG_VERSION_H
#define MVG_VERSION_H

#define MVG_VERSION_MAJOR 0
#define MVG_VERSION_MINOR 1
#define MVG_VERSION_PATCH 0

/* "MAJOR.MINOR.PATCH" as a string literal, and MAJOR*10000+MINOR*100+PATCH
 * for #if comparisons. */
#define MVG__STR2(x) #x
#define MVG__STR(x) MVG__STR2(x)
#define MVG_VERSION_STRING                                                    \
    MVG__STR(MVG_VERSION_MAJOR) "." MVG__STR(MVG_VERSION_MINOR) "."           \
    MVG__STR(MVG_VERSION_PATCH)
#define MVG_VERSION_NUMBER                                                    \
    (MVG_VERSION_MAJOR * 10000 + MVG_VERSION_MINOR * 100 + MVG_VERSION_PATCH)

#ifdef __cplusplus
extern "C" {
#endif

/* The version of the library linked (src/core/version.c), which may differ
 * from MVG_VERSION_STRING of the header compiled against when a shared
 * library was replaced: "MAJOR.MINOR.PATCH", a static string, never NULL.
 * major/minor/patch, each optional (NULL to skip), receive the numbers.
 * Reentrant; no failure. */
const char *mvg_version(int *major, int *minor, int *patch);

/* Precision of the library linked: "double" or "float" (static string). */
const char *mvg_version_real(void);

/* ---- link-time guard: header and library must agree on mvg_real.
 * A program compiled for float (-DMVG_REAL_FLOAT) and linked with the
 * double library, or the other way round, must fail to link rather than run
 * with mismatched types.  Two references do it:
 *  1. mvg_arena_init, which every program that gives the library a
 *     workspace calls, is the symbol mvg_arena_init_float in the float
 *     library and header (the macro below; the double one keeps its name),
 *     so either mismatch leaves it undefined:
 *         undefined reference to `mvg_arena_init_float'
 *  2. with gcc and clang, every translation unit that includes an mvg
 *     header also keeps a pointer to the object the library of its own
 *     precision and ABI major defines (src/core/version.c):
 *         undefined reference to `mvg_abi_0_float_library_needed'
 *     This catches programs that never make an arena, but a link with
 *     --gc-sections drops the pointer before the check, so there 1. is
 *     the guard.
 * A program can also compare mvg_version_real() or mvg_build_real_size()
 * with its own sizeof(mvg_real) at start-up. */
#ifdef MVG_REAL_FLOAT
#define mvg_arena_init mvg_arena_init_float
#endif
#define MVG__ABI3(M, R) mvg_abi_##M##_##R##_library_needed
#define MVG__ABI2(M, R) MVG__ABI3(M, R)
#ifdef MVG_REAL_FLOAT
#define MVG__ABI_SYM MVG__ABI2(MVG_VERSION_MAJOR, float)
#else
#define MVG__ABI_SYM MVG__ABI2(MVG_VERSION_MAJOR, double)
#endif
extern const char MVG__ABI_SYM;
#if (defined(__GNUC__) || defined(__clang__)) && !defined(MVG__BUILDING_LIBRARY)
/* `used`: kept in every object even though nothing reads it; the
 * reference, not the value, is the point. */
static const char *const mvg__abi_guard __attribute__((used)) = &MVG__ABI_SYM;
#endif

#ifdef __cplusplus
}
#endif

#endif
