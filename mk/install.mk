# mk/install.mk - shared libraries, make install, make uninstall (issue 20).
#
#   make shared         $(BUILD)/libmvg.so.$(MVG_VERSION) (soname libmvg.so.MAJOR)
#                       and libmvgio.so likewise, from -fPIC objects; only the
#                       mvg_ API is exported (pkg/libmvg.map), and libmvg.so
#                       links with -Wl,--no-undefined against the C library
#                       alone (no -lm: it must not need it)
#   make install        PREFIX=/usr/local DESTDIR= (staging root) and the
#                       usual BINDIR LIBDIR INCLUDEDIR MANDIR PKGCONFIGDIR
#                       CMAKEDIR DOCDIR; installs the current variant
#                       (REAL=float installs the float build, whose mvg.pc and
#                       CMake targets add -DMVG_REAL_FLOAT)
#   make uninstall      removes exactly what install put there
#   make check-install  tools/check_install.sh: install into a scratch prefix,
#                       build and run programs with pkg-config only and with
#                       CMake's find_package(mvg), uninstall (CI: ci-extra)
#
# Installed: bin/mvg, lib/libmvg.{a,so*}, lib/libmvgio.{a,so*},
# include/mvg.h + include/mvg/*.h, lib/pkgconfig/mvg.pc + mvgio.pc,
# lib/cmake/mvg/mvgConfig.cmake + mvgConfigVersion.cmake,
# share/man/man1/mvg.1, share/doc/mvg/{LICENSE,CHANGELOG.md,README.md}.

PREFIX ?= /usr/local
DESTDIR ?=
BINDIR ?= $(PREFIX)/bin
LIBDIR ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
MANDIR ?= $(PREFIX)/share/man
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
CMAKEDIR ?= $(LIBDIR)/cmake/mvg
DOCDIR ?= $(PREFIX)/share/doc/mvg
INSTALL ?= install

SO_MAJOR := libmvg.so.$(MVG_VERSION_MAJOR)
SO_FULL  := libmvg.so.$(MVG_VERSION)
IOSO_MAJOR := libmvgio.so.$(MVG_VERSION_MAJOR)
IOSO_FULL  := libmvgio.so.$(MVG_VERSION)
SHLIB   := $(BUILD)/$(SO_FULL)
IOSHLIB := $(BUILD)/$(IOSO_FULL)
PIC_OBJ    := $(LIB_SRC:%.c=$(BUILD)/pic/%.o)
PIC_IO_OBJ := $(IO_SRC:%.c=$(BUILD)/pic/%.o)

$(BUILD)/pic/src/%.o: src/%.c $(HDRS) src/core/libc_only.h
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_LIB) -fPIC -c $< -o $@
$(BUILD)/pic/src/io/%.o: src/io/%.c $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_IO) -fPIC -c $< -o $@

$(SHLIB): $(PIC_OBJ) pkg/libmvg.map
	$(CC) -shared $(SANFLAGS) -Wl,-soname,$(SO_MAJOR) -Wl,--version-script=pkg/libmvg.map \
	  -Wl,--no-undefined $(PIC_OBJ) -o $@ $(LDLIBS_EXTRA)
	ln -sf $(SO_FULL) $(BUILD)/$(SO_MAJOR)
	ln -sf $(SO_MAJOR) $(BUILD)/libmvg.so
$(IOSHLIB): $(PIC_IO_OBJ) $(SHLIB) pkg/libmvg.map
	$(CC) -shared $(SANFLAGS) -Wl,-soname,$(IOSO_MAJOR) -Wl,--version-script=pkg/libmvg.map \
	  -Wl,--no-undefined $(PIC_IO_OBJ) $(SHLIB) -o $@ -lm
	ln -sf $(IOSO_FULL) $(BUILD)/$(IOSO_MAJOR)
	ln -sf $(IOSO_MAJOR) $(BUILD)/libmvgio.so

# pkg-config and CMake files for this variant and these directories
PKG_DIR := $(BUILD)/pkg
PKG_SUBST = sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$(LIBDIR)|g' \
  -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|g' -e 's|@VERSION@|$(MVG_VERSION)|g' \
  -e 's|@MAJOR@|$(MVG_VERSION_MAJOR)|g' -e 's|@REAL@|$(REAL)|g' \
  -e 's|@CFLAGS_REAL@|$(if $(filter float,$(REAL)), -DMVG_REAL_FLOAT)|g' \
  -e 's|@CMAKE_DEFS@|$(if $(filter float,$(REAL)),MVG_REAL_FLOAT)|g'
PKG_FILES := $(PKG_DIR)/mvg.pc $(PKG_DIR)/mvgio.pc $(PKG_DIR)/mvgConfig.cmake $(PKG_DIR)/mvgConfigVersion.cmake
# regenerated on every call: PREFIX and the directories come from the command line
.PHONY: pkg-files-force
pkg-files-force:
$(PKG_DIR)/%: pkg/%.in include/mvg/version.h pkg-files-force
	@mkdir -p $(dir $@)
	@$(PKG_SUBST) $< > $@

.PHONY: shared install uninstall check-install
shared: $(SHLIB) $(IOSHLIB)

install: $(LIB) $(IOLIB) $(SHLIB) $(IOSHLIB) $(MVG_CLI) $(PKG_FILES) docs/mvg.1
	$(INSTALL) -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCLUDEDIR)/mvg \
	  $(DESTDIR)$(PKGCONFIGDIR) $(DESTDIR)$(CMAKEDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(DOCDIR)
	$(INSTALL) -m 755 $(MVG_CLI) $(DESTDIR)$(BINDIR)/mvg
	$(INSTALL) -m 644 $(LIB) $(IOLIB) $(DESTDIR)$(LIBDIR)/
	$(INSTALL) -m 755 $(SHLIB) $(IOSHLIB) $(DESTDIR)$(LIBDIR)/
	ln -sf $(SO_FULL) $(DESTDIR)$(LIBDIR)/$(SO_MAJOR)
	ln -sf $(SO_MAJOR) $(DESTDIR)$(LIBDIR)/libmvg.so
	ln -sf $(IOSO_FULL) $(DESTDIR)$(LIBDIR)/$(IOSO_MAJOR)
	ln -sf $(IOSO_MAJOR) $(DESTDIR)$(LIBDIR)/libmvgio.so
	$(INSTALL) -m 644 include/mvg.h $(DESTDIR)$(INCLUDEDIR)/
	$(INSTALL) -m 644 $(wildcard include/mvg/*.h) $(DESTDIR)$(INCLUDEDIR)/mvg/
	$(INSTALL) -m 644 $(PKG_DIR)/mvg.pc $(PKG_DIR)/mvgio.pc $(DESTDIR)$(PKGCONFIGDIR)/
	$(INSTALL) -m 644 $(PKG_DIR)/mvgConfig.cmake $(PKG_DIR)/mvgConfigVersion.cmake $(DESTDIR)$(CMAKEDIR)/
	$(INSTALL) -m 644 docs/mvg.1 $(DESTDIR)$(MANDIR)/man1/mvg.1
	$(INSTALL) -m 644 LICENSE CHANGELOG.md README.md $(DESTDIR)$(DOCDIR)/

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/mvg
	rm -f $(addprefix $(DESTDIR)$(LIBDIR)/,libmvg.a libmvgio.a $(SO_FULL) $(SO_MAJOR) libmvg.so $(IOSO_FULL) $(IOSO_MAJOR) libmvgio.so)
	rm -f $(DESTDIR)$(INCLUDEDIR)/mvg.h $(addprefix $(DESTDIR)$(INCLUDEDIR)/mvg/,$(notdir $(wildcard include/mvg/*.h)))
	rm -f $(DESTDIR)$(PKGCONFIGDIR)/mvg.pc $(DESTDIR)$(PKGCONFIGDIR)/mvgio.pc
	rm -f $(DESTDIR)$(CMAKEDIR)/mvgConfig.cmake $(DESTDIR)$(CMAKEDIR)/mvgConfigVersion.cmake
	rm -f $(DESTDIR)$(MANDIR)/man1/mvg.1
	rm -f $(addprefix $(DESTDIR)$(DOCDIR)/,LICENSE CHANGELOG.md README.md)
	-rmdir $(DESTDIR)$(INCLUDEDIR)/mvg $(DESTDIR)$(CMAKEDIR) $(DESTDIR)$(DOCDIR) 2>/dev/null

check-install:
	@tools/check_install.sh

ci-extra:: check-install

# the version's copies agree with include/mvg/version.h
.PHONY: check-version
check-version:
	@tools/check_version.sh
ci-extra:: check-version
