# camcal - plain C99 Makefile.
#
#   make            the binary ./camcal and the library libcamcal.a
#   make check      install missing packages, build, run every test
#   make demo       install missing packages, calibrate the bundled sample
#   make sanitize   the tests built with AddressSanitizer + UBSan
#   make valgrind   the CLI tests under valgrind's memcheck
#   make bench      the benchmark, also against the previous release
#                   (CAMCAL_RELEASE=REV); not part of check
#   make fuzz       the libFuzzer targets (clang), FUZZ_SECONDS each
#   make install    PREFIX=/usr/local DESTDIR= MANDIR=$(PREFIX)/share/man
#   make static     $(B)/camcal-static: libc, libyaml, LAPACK/BLAS inside;
#                   tests/static.sh runs it in an empty root
#   make cross-check ARCH=arm64|armhf
#                   cross-compile in build-$(ARCH), run make check and the
#                   static binary's test under qemu-user (README "On a
#                   small machine"); any target takes ARCH=
#
# The tree is layered (README "Layout"): src/lib is the calibration
# library, src/format the camera files and plots on top of it, src/cli the
# command line, which is compiled against include/ alone.

PREFIX  = /usr/local
BINDIR  = $(PREFIX)/bin
LIBDIR  = $(PREFIX)/lib
INCDIR  = $(PREFIX)/include
MANDIR  = $(PREFIX)/share/man
PCDIR   = $(LIBDIR)/pkgconfig

CC      = cc
OBJCOPY = objcopy
NM      = nm
PKG_CONFIG = pkg-config
# RUN: the command prefix that runs a built program (empty: run it).
RUN     =
B       = build
# the check suites' and shell tests' environment (cross builds set them)
CK_ENV  =
SUITE_TIMEOUT =
HOSTILE_ENV =
INSTALL_ENV =

# Cross builds: ARCH=arm64 or armhf takes Debian's cross compiler and the
# target's multiarch libraries (tools/deps.sh installs both), builds in
# build-$(ARCH) and runs what it built under qemu-user, with the cross
# toolchain's root for the dynamic loader.  Each of these may still be set
# on the command line.
ARCH    =
TRIPLET_arm64 = aarch64-linux-gnu
TRIPLET_armhf = arm-linux-gnueabihf
QEMU_arm64 = qemu-aarch64-static
QEMU_armhf = qemu-arm-static
ifneq ($(ARCH),)
TRIPLET = $(TRIPLET_$(ARCH))
ifeq ($(TRIPLET),)
$(error ARCH=$(ARCH): the cross targets are arm64 and armhf)
endif
CC      = $(TRIPLET)-gcc
OBJCOPY = $(TRIPLET)-objcopy
NM      = $(TRIPLET)-nm
PCLIBDIR = /usr/lib/$(TRIPLET)/pkgconfig:/usr/share/pkgconfig
PKG_CONFIG = PKG_CONFIG_LIBDIR=$(PCLIBDIR) pkg-config
# tests/install.sh runs pkg-config itself: the target's .pc files
INSTALL_ENV = PKG_CONFIG_LIBDIR=$(PCLIBDIR)
RUN     = $(QEMU_$(ARCH)) -L /usr/$(TRIPLET)
B       = build-$(ARCH)
# check's fork mode does not survive qemu-user 7.2 (the forked test spins
# on arm64, crashes on armhf): the suites run each test in one process,
# which also means without check's per-test time-outs (a whole suite has
# 15 minutes; the slowest, test_io, takes under one).  Emulated code is
# 3-10 times slower here (hostile.sh's slowest case: 0.7 s natively, 2.9 s
# on arm64): hostile.sh's per-case limits grow to keep that margin.
CK_ENV  = CK_FORK=no
SUITE_TIMEOUT = timeout 900
HOSTILE_ENV = HOSTILE_TIMEOUT=60 HOSTILE_LIMIT=30
endif
# LAPACK and BLAS: static (the default) links Debian's reference LAPACK and
# BLAS archives into the binary, so that it starts without loading them
# and runs where they are not installed; shared links the system's
# LAPACKE/LAPACK/BLAS (whatever the alternatives select, e.g. OpenBLAS).
# README "Linear algebra" gives the measurements behind the choice.
LAPACK  = static
MULTIARCH = $(shell $(CC) -print-multiarch 2>/dev/null)
SYSLIB  = /usr/lib/$(MULTIARCH)
LAPACK_LIBS_static = $(SYSLIB)/liblapacke.a $(SYSLIB)/lapack/liblapack.a \
          $(SYSLIB)/blas/libblas.a \
          $(shell $(CC) -print-file-name=libgfortran.a) \
          $(filter /%,$(shell $(CC) -print-file-name=libquadmath.a)) \
          -static-libgcc
LAPACK_LIBS_shared = $(shell $(PKG_CONFIG) --libs lapacke lapack blas 2>/dev/null)
LAPACK_LIBS = $(LAPACK_LIBS_$(LAPACK))
# Flags are expanded when used, so that `make check` can install the
# packages first and then find them.
YAML_CFLAGS = $(shell $(PKG_CONFIG) --cflags yaml-0.1 2>/dev/null)
YAML_LIBS   = $(shell $(PKG_CONFIG) --libs yaml-0.1 2>/dev/null)
LAPACK_CFLAGS = $(shell $(PKG_CONFIG) --cflags lapacke 2>/dev/null)
CHECK_CFLAGS = $(shell $(PKG_CONFIG) --cflags check 2>/dev/null)
CHECK_LIBS   = $(shell $(PKG_CONFIG) --libs check 2>/dev/null)

WARN    = -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
CFLAGS  = -O3 -g
# 64-bit file offsets everywhere: on 32-bit targets (armhf) fopen would
# otherwise refuse inputs over 2 GiB (EOVERFLOW)
STD     = -std=c99 -D_POSIX_C_SOURCE=200809L -D_FILE_OFFSET_BITS=64
LDLIBS  = $(YAML_LIBS) $(LAPACK_LIBS) -lm
# make static: everything from archives, libc included
STATIC_LDLIBS = $(SYSLIB)/libyaml.a $(LAPACK_LIBS_static) -lm

LIB_SRC = src/lib/status.c src/lib/points.c src/lib/text.c src/lib/corr.c \
          src/lib/linalg.c \
          src/lib/spread.c src/lib/rotation.c src/lib/camera.c \
          src/lib/poly.c src/lib/radial.c src/lib/fisheye.c \
          src/lib/distort.c src/lib/model.c src/lib/reproj.c src/lib/dlt.c \
          src/lib/decompose.c src/lib/lm.c src/lib/normal.c src/lib/refine.c \
          src/lib/ransac.c src/lib/reject.c src/lib/affine.c \
          src/lib/planar.c src/lib/fisheye_init.c src/lib/calib.c \
          src/lib/joint.c src/lib/board.c src/lib/weak.c src/lib/cov.c \
          src/lib/diff.c src/lib/rig.c src/lib/rectify.c
FMT_SRC = src/format/format.c src/format/emit.c src/format/reader.c \
          src/format/camcal_yaml.c src/format/camcal_views.c src/format/camcal_cov.c \
          src/format/opencv_yaml.c \
          src/format/ros_yaml.c src/format/kalibr_yaml.c \
          src/format/camfile.c src/format/svg.c src/format/svg_map.c \
          src/format/rigfile.c src/format/rig_yaml.c src/format/rig_stereo.c
CLI_SRC = src/cli/main.c src/cli/cli.c src/cli/output.c \
          src/cli/cmd_calibrate.c src/cli/calibrate_out.c \
          src/cli/calibrate_run.c src/cli/views.c src/cli/cmd_project.c \
          src/cli/cmd_unproject.c \
          src/cli/cmd_board.c \
          src/cli/cmd_decompose.c src/cli/cmd_convert.c src/cli/cmd_info.c \
          src/cli/imagemap.c src/cli/cmd_diff.c src/cli/report.c \
          src/cli/calibrate_rig.c

LIB_OBJ = $(LIB_SRC:src/%.c=$(B)/%.o) $(FMT_SRC:src/%.c=$(B)/%.o)
CLI_OBJ = $(CLI_SRC:src/%.c=$(B)/%.o)

TESTS   = test_io test_points test_emit test_dlt test_decompose test_model test_distort test_lm \
          test_calib test_ransac test_weak test_affine test_planar \
          test_joint test_warp test_yaml test_nist test_api test_sizes \
          test_cov test_rig test_rectify test_rigyaml
TEST_BIN = $(TESTS:%=$(B)/tests/%)

# Each layer sees what is below it, and the command line only include/.
LIB_CFLAGS = $(STD) $(WARN) $(CFLAGS) -Iinclude -Isrc/lib $(LAPACK_CFLAGS)
FMT_CFLAGS = $(LIB_CFLAGS) -Isrc/format $(YAML_CFLAGS)
CLI_CFLAGS = $(STD) $(WARN) $(CFLAGS) -Iinclude
TEST_CFLAGS = $(FMT_CFLAGS) $(CHECK_CFLAGS) -Itests

# A cross build leaves the top directory's camcal and libcamcal.a alone.
ifeq ($(ARCH),)
all: camcal libcamcal.a
else
all: $(B)/camcal $(B)/libcamcal.a
endif

# The configuration a build was made with: a change of compiler, flags or
# LAPACK linking rebuilds everything (the file changes only when it must).
CONFIG = $(CC) | $(CFLAGS) | $(LDFLAGS) | $(LAPACK) | $(LDLIBS)
$(B)/config: FORCE
	@mkdir -p $(B)
	@echo '$(CONFIG)' | cmp -s - $@ || echo '$(CONFIG)' > $@

$(B)/lib/%.o: src/lib/%.c $(B)/config
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) -MMD -MP -c -o $@ $<

$(B)/format/%.o: src/format/%.c $(B)/config
	@mkdir -p $(@D)
	$(CC) $(FMT_CFLAGS) -MMD -MP -c -o $@ $<

$(B)/cli/%.o: src/cli/%.c $(B)/config
	@mkdir -p $(@D)
	$(CC) $(CLI_CFLAGS) -MMD -MP -c -o $@ $<

$(B)/tests/%.o: tests/%.c $(B)/config
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -MMD -MP -c -o $@ $<

# The tests, the fuzzers and the benchmark link the objects themselves
# (internal functions included); libcamcal.a is one relocatable object in
# which only the public cc_ API stays global.
$(B)/libinternal.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $(LIB_OBJ)

$(B)/libcamcal.a: $(LIB_OBJ)
	$(CC) -r -nostdlib -o $(B)/camcal-lib.o $(LIB_OBJ)
	$(OBJCOPY) -w --localize-symbol='cci_*' $(B)/camcal-lib.o
	rm -f $@
	ar rcs $@ $(B)/camcal-lib.o

# The binary is linked in $(B) (build-san keeps its own) and copied up.
$(B)/camcal: $(CLI_OBJ) $(B)/libcamcal.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(CLI_OBJ) $(B)/libcamcal.a $(LDLIBS)

camcal: $(B)/camcal
	cp $(B)/camcal $@

libcamcal.a: $(B)/libcamcal.a
	cp $(B)/libcamcal.a $@

$(B)/tests/test_nist: $(B)/tests/test_nist.o $(B)/tests/nist.o $(B)/libinternal.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(CHECK_LIBS) $(LDLIBS)

# The interoperability test's probe of the lens models (public API only).
$(B)/tests/lensprobe: $(B)/tests/lensprobe.o $(B)/libcamcal.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# The rig test's synthetic views (public API only).
$(B)/tests/riggen: $(B)/tests/riggen.o $(B)/libcamcal.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# The interoperability test's probe of the stereo rectification (public API only).
$(B)/tests/rectify_dump: $(B)/tests/rectify_dump.o $(B)/libcamcal.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# and of the rig files
$(B)/tests/rigprobe: $(B)/tests/rigprobe.o $(B)/libcamcal.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(B)/tests/test_%: $(B)/tests/test_%.o $(B)/tests/testutil.o $(B)/libinternal.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(CHECK_LIBS) $(LDLIBS)

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(B)/tests/*.d

deps:
	@ARCH='$(ARCH)' CC='$(CC)' sh tools/deps.sh

check: deps
	@$(MAKE) --no-print-directory test-run

# The binary the shell tests run: itself, or under cross a script that
# starts it under $(RUN) (the tests take the path of one executable).
ifeq ($(RUN),)
TEST_CAMCAL = ./$(B)/camcal
TEST_PROBE = ./$(B)/tests/lensprobe
TEST_RIGGEN = ./$(B)/tests/riggen
TEST_RECT = ./$(B)/tests/rectify_dump
TEST_RIGPROBE = ./$(B)/tests/rigprobe
else
TEST_CAMCAL = ./$(B)/camcal-run
TEST_PROBE = ./$(B)/tests/lensprobe-run
TEST_RIGGEN = ./$(B)/tests/riggen-run
TEST_RECT = ./$(B)/tests/rectify_dump-run
TEST_RIGPROBE = ./$(B)/tests/rigprobe-run
endif

$(B)/camcal-run: $(B)/config
	@mkdir -p $(B)
	printf '#!/bin/sh\nexec %s "%s" "$$@"\n' '$(RUN)' '$(CURDIR)/$(B)/camcal' >$@
	chmod +x $@

$(B)/tests/lensprobe-run: $(B)/config
	@mkdir -p $(@D)
	printf '#!/bin/sh\nexec %s "%s" "$$@"\n' '$(RUN)' '$(CURDIR)/$(B)/tests/lensprobe' >$@
	chmod +x $@

$(B)/tests/riggen-run: $(B)/config
	@mkdir -p $(@D)
	printf '#!/bin/sh\nexec %s "%s" "$$@"\n' '$(RUN)' '$(CURDIR)/$(B)/tests/riggen' >$@
	chmod +x $@

$(B)/tests/rectify_dump-run: $(B)/config
	@mkdir -p $(@D)
	printf '#!/bin/sh\nexec %s "%s" "$$@"\n' '$(RUN)' '$(CURDIR)/$(B)/tests/rectify_dump' >$@
	chmod +x $@

$(B)/tests/rigprobe-run: $(B)/config
	@mkdir -p $(@D)
	printf '#!/bin/sh\nexec %s "%s" "$$@"\n' '$(RUN)' '$(CURDIR)/$(B)/tests/rigprobe' >$@
	chmod +x $@

test-run: $(B)/camcal $(B)/libcamcal.a $(TEST_BIN) $(TEST_CAMCAL) \
          $(B)/tests/lensprobe $(TEST_PROBE) $(B)/tests/riggen $(TEST_RIGGEN) \
          $(B)/tests/rectify_dump $(TEST_RECT) $(B)/tests/rigprobe \
          $(TEST_RIGPROBE)
	@set -e; for t in $(TEST_BIN); do echo "== $$t"; $(CK_ENV) CK_DEFAULT_TIMEOUT=120 CK_TIMEOUT_MULTIPLIER=3 $(SUITE_TIMEOUT) $(RUN) ./$$t; done
	@echo "== tests/symbols.sh"; CC='$(CC)' NM='$(NM)' sh tests/symbols.sh $(B)/libcamcal.a include/camcal.h
	@echo "== tests/cli.sh"; sh tests/cli.sh $(TEST_CAMCAL)
	@echo "== tests/hostile.sh"; $(HOSTILE_ENV) sh tests/hostile.sh $(TEST_CAMCAL)
	@echo "== tests/trust.sh"; sh tests/trust.sh $(TEST_CAMCAL)
	@echo "== tests/paths.sh"; sh tests/paths.sh $(TEST_CAMCAL)
	@echo "== tests/agree.sh"; sh tests/agree.sh $(TEST_CAMCAL)
	@echo "== tests/board.sh"; sh tests/board.sh $(TEST_CAMCAL)
	@echo "== tests/rays.sh"; sh tests/rays.sh $(TEST_CAMCAL)
	@echo "== tests/interop_opencv.sh"; sh tests/interop_opencv.sh $(TEST_CAMCAL) $(TEST_PROBE) $(TEST_RECT) $(TEST_RIGPROBE)
	@echo "== tests/rig.sh"; sh tests/rig.sh $(TEST_CAMCAL) $(TEST_RIGGEN)
	@echo "== tests/install.sh"; if [ "$(INSTALL_TEST)" = no ]; then \
	    echo "skipped: the install test builds its own (unsanitized) library"; \
	else $(INSTALL_ENV) CC='$(CC)' CAMCAL_RUN='$(RUN)' sh tests/install.sh; fi

# A fully static binary (libc, libyaml, LAPACK/BLAS and libgfortran
# inside), stripped: the one file to copy onto a board.  glibc's static
# libc is fine here: camcal looks up no users, hosts or locales.
$(B)/camcal-static: $(CLI_OBJ) $(B)/libcamcal.a
	$(CC) $(CFLAGS) $(LDFLAGS) -static -o $@.full $(CLI_OBJ) $(B)/libcamcal.a $(STATIC_LDLIBS)
	$(OBJCOPY) --strip-all $@.full $@
	rm -f $@.full

static: deps
	@$(MAKE) --no-print-directory $(B)/camcal-static $(B)/camcal
	@ls -l $(B)/camcal-static | awk '{ print $$5 " bytes: " $$NF }'
	@echo "== tests/static.sh"; QEMU='$(if $(RUN),$(QEMU_$(ARCH)))' DYN_RUN='$(RUN)' \
	    sh tests/static.sh ./$(B)/camcal-static ./$(B)/camcal

# make check for another architecture, under emulation: the same suites,
# then the static binary's test.  Times of each part are printed.
cross-check:
	@[ -n "$(ARCH)" ] || { echo "make cross-check ARCH=arm64|armhf"; exit 2; }
	@$(MAKE) --no-print-directory deps
	@t0=$$(date +%s); $(MAKE) --no-print-directory test-run && \
	t1=$$(date +%s) && $(MAKE) --no-print-directory static && \
	t2=$$(date +%s) && echo "== tests/large.sh" && \
	sh tests/large.sh $(TEST_CAMCAL) && t3=$$(date +%s) && \
	echo "cross-check ARCH=$(ARCH): build and make check $$((t1 - t0)) s," \
	    "static $$((t2 - t1)) s, large file $$((t3 - t2)) s"

demo: deps
	@$(MAKE) --no-print-directory camcal
	@sh tools/demo.sh ./camcal data/sample.txt data/sample_truth.yaml

# The sanitizer build lives in its own directory and runs every test.
sanitize: deps
	@$(MAKE) --no-print-directory B=build-san INSTALL_TEST=no \
	    CFLAGS="-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
	    LDFLAGS="-fsanitize=address,undefined" test-run

valgrind: deps
	@$(MAKE) --no-print-directory camcal
	@command -v valgrind >/dev/null || { echo "valgrind is not installed"; exit 1; }
	CAMCAL_WRAP="valgrind -q --error-exitcode=99 --leak-check=full" \
	    sh tests/cli.sh ./camcal
	CAMCAL_WRAP="valgrind -q --error-exitcode=99 --leak-check=full" \
	    sh tests/hostile.sh ./camcal
	CAMCAL_WRAP="valgrind -q --error-exitcode=99 --leak-check=full" \
	    sh tests/trust.sh ./camcal
	CAMCAL_WRAP="valgrind -q --error-exitcode=99 --leak-check=full" \
	    sh tests/paths.sh ./camcal
	CAMCAL_WRAP="valgrind -q --error-exitcode=99 --leak-check=full" \
	    sh tests/agree.sh ./camcal
	@$(MAKE) --no-print-directory $(B)/tests/riggen
	CAMCAL_WRAP="valgrind -q --error-exitcode=99 --leak-check=full" \
	    sh tests/rig.sh ./camcal ./$(B)/tests/riggen

camcal.pc: Makefile FORCE
	printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$(LIBDIR)' 'includedir=$(INCDIR)' '' \
	    'Name: camcal' 'Description: geometric camera calibration' \
	    'Version: 0.1.0' 'Requires.private: yaml-0.1 lapacke' \
	    'Cflags: -I$${includedir}' \
	    'Libs: -L$${libdir} -lcamcal -lyaml -llapacke -llapack -lblas -lm' > $@

install: $(B)/camcal $(B)/libcamcal.a camcal.pc
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCDIR) \
	    $(DESTDIR)$(PCDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5
	cp $(B)/camcal $(DESTDIR)$(BINDIR)/camcal
	cp $(B)/libcamcal.a $(DESTDIR)$(LIBDIR)/libcamcal.a
	cp include/camcal.h $(DESTDIR)$(INCDIR)/camcal.h
	cp camcal.pc $(DESTDIR)$(PCDIR)/camcal.pc
	cp man/camcal.1 $(DESTDIR)$(MANDIR)/man1/camcal.1
	cp man/camcal.5 $(DESTDIR)$(MANDIR)/man5/camcal.5

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/camcal $(DESTDIR)$(LIBDIR)/libcamcal.a \
	    $(DESTDIR)$(INCDIR)/camcal.h $(DESTDIR)$(PCDIR)/camcal.pc \
	    $(DESTDIR)$(MANDIR)/man1/camcal.1 $(DESTDIR)$(MANDIR)/man5/camcal.5

# The benchmark (bench/README.md); not part of check.  It wraps
# the solver (cci_lm_solve) to count the LM's evaluations (section l).
$(B)/bench: bench/bench.c tests/testutil.c tests/testutil.h $(B)/libinternal.a
	@mkdir -p $(B)
	$(CC) $(TEST_CFLAGS) $(LDFLAGS) -Wl,--wrap=cci_lm_solve -o $@ \
	    bench/bench.c tests/testutil.c $(B)/libinternal.a $(LDLIBS)

# bench/release.sh builds the previous release (CAMCAL_RELEASE=REV) and
# compares; when it cannot, it says so and the rest still runs.
bench: deps
	@$(MAKE) --no-print-directory camcal $(B)/bench $(B)/camcal-static
	./$(B)/bench --camcal ./camcal --sample data/sample.txt \
	    --static ./$(B)/camcal-static
	-sh bench/release.sh ./camcal ./$(B)/bench
	python3 bench/compare_opencv.py --camcal ./camcal --bench ./$(B)/bench \
	    data/sample.txt
	python3 bench/count_ops.py --bench ./$(B)/bench

# libFuzzer targets (clang): make fuzz FUZZ_SECONDS=600
FUZZ_SECONDS = 60
fuzz: deps
	@sh tools/fuzz.sh $(FUZZ_SECONDS)

# A variable's value, for the scripts (tools/fuzz.sh): make print-LDLIBS
print-%:
	@echo '$($*)'

clean:
	rm -rf build build-san build-fuzz build-arm64 build-armhf camcal \
	    libcamcal.a camcal.pc

FORCE:

.PHONY: all deps check test-run demo sanitize valgrind bench fuzz install uninstall \
	clean static cross-check
