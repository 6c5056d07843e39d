#!/bin/sh
# tools/check_version.sh - the version is written once, in
# include/mvg/version.h; every copy must agree with it (make check-version,
# in ci-extra):
#   docs/mvg.1          the .TH line's "mvg MAJOR.MINOR.PATCH"
#   wasm/package.json   "version" (the JavaScript package's)
#   CHANGELOG.md        has a "## MAJOR.MINOR.PATCH" section
# mvg.pc and the CMake package are generated from the header (mk/install.mk)
# and the library reports it through mvg_version() (tests/test_nolibm.c).
set -eu
v=$(sed -n 's/^#define MVG_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]*\).*/\2/p' include/mvg/version.h | paste -sd. -)
bad=0
check() { # what found
    if [ "$2" = "$v" ]; then echo "check-version: $1: $2"; else echo "check-version: $1 says '$2', include/mvg/version.h says $v" >&2; bad=1; fi
}
check docs/mvg.1 "$(sed -n 's/^\.TH .*"mvg \([0-9.]*\)".*/\1/p' docs/mvg.1)"
if [ -f wasm/package.json ]; then
    check wasm/package.json "$(sed -n 's/^ *"version": *"\([^"]*\)".*/\1/p' wasm/package.json | head -1)"
fi
grep -q "^## $v\b" CHANGELOG.md && echo "check-version: CHANGELOG.md: section $v" || { echo "check-version: CHANGELOG.md has no '## $v' section" >&2; bad=1; }
exit $bad
