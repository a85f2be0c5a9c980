# camcal - plain C99 Makefile.
#
#   make            the binary ./camcal and the library libcamcal.a
#   make check      install missing packages, build, run every test
#   make demo       install missing packages, calibrate the bundled sample
#   make sanitize   the tests built with AddressSanitizer + UBSan
#   make valgrind   the CLI tests under valgrind's memcheck
#   make bench      the benchmark (not part of check)
#   make install    PREFIX=/usr/local DESTDIR= MANDIR=$(PREFIX)/share/man

PREFIX  = /usr/local
BINDIR  = $(PREFIX)/bin
LIBDIR  = $(PREFIX)/lib
INCDIR  = $(PREFIX)/include
MANDIR  = $(PREFIX)/share/man
PCDIR   = $(LIBDIR)/pkgconfig

CC      = cc
# The dense kernels: la (C, the default: nothing to load at start-up) or
# lapacke (LAPACKE/OpenBLAS).  The tests check la.c against LAPACKE either way.
LA      = la
LA_PKGS_la =
LA_PKGS_lapacke = lapacke openblas
LA_SRC_la = src/la.c
LA_SRC_lapacke = src/la_lapacke.c
PKGS    = yaml-0.1 $(LA_PKGS_$(LA))
TEST_PKGS = check lapacke openblas
# Flags are expanded when used, so that `make check` can install the
# packages first and then find them.
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CHECK_CFLAGS = $(shell pkg-config --cflags $(TEST_PKGS) 2>/dev/null)
CHECK_LIBS   = $(shell pkg-config --libs $(TEST_PKGS) 2>/dev/null)

WARN    = -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
CFLAGS  = -O3 -g
ALL_CFLAGS = -std=c99 -D_POSIX_C_SOURCE=200809L $(WARN) $(CFLAGS) \
             -Iinclude -Isrc $(PKG_CFLAGS)
LDLIBS  = $(PKG_LIBS) -lm

B = build

LIB_SRC = src/status.c src/io.c src/dlt.c src/camera.c src/decompose.c \
          src/model.c src/lm.c src/refine.c src/robust.c src/affine.c src/calib.c src/planar.c src/joint.c \
          $(LA_SRC_$(LA)) \
          src/yaml_util.c \
          src/yaml_camcal.c src/yaml_opencv.c src/yaml_ros.c src/camfile.c \
          src/svg.c
CLI_SRC = src/main.c src/cli.c src/cmd_calibrate.c src/cmd_tools.c \
          src/cmd_camera.c
HDR     = include/camcal.h src/internal.h src/model.h src/refine.h \
          src/robust.h src/planar.h src/la.h src/yaml_util.h src/camfile.h \
          src/cli.h src/cmd.h

LIB_OBJ = $(LIB_SRC:src/%.c=$(B)/%.o)
CLI_OBJ = $(CLI_SRC:src/%.c=$(B)/%.o)

# test_la checks la.c itself (against LAPACKE): only in the default build
TEST_LA_la = test_la
TESTS   = $(TEST_LA_$(LA)) test_io test_dlt test_decompose test_model test_lm test_calib \
          test_affine test_planar test_joint \
          test_yaml test_nist
TEST_BIN = $(TESTS:%=$(B)/tests/%)

all: camcal libcamcal.a

# The binary is linked in $(B) (build-san keeps its own) and copied up.
$(B)/camcal: $(CLI_OBJ) $(B)/libcamcal.a
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $(CLI_OBJ) $(B)/libcamcal.a $(LDLIBS)

camcal: build/camcal
	cp build/camcal $@

libcamcal.a: build/libcamcal.a
	cp build/libcamcal.a $@

$(B)/libcamcal.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $(LIB_OBJ)

$(B)/%.o: src/%.c $(HDR)
	@mkdir -p $(B)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

$(B)/tests/%.o: tests/%.c $(HDR) tests/testutil.h tests/nist.h tests/suite_main.h
	@mkdir -p $(B)/tests
	$(CC) $(ALL_CFLAGS) $(CHECK_CFLAGS) -Itests -c -o $@ $<

$(B)/tests/test_nist: $(B)/tests/test_nist.o $(B)/tests/nist.o $(B)/libcamcal.a
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(CHECK_LIBS) $(LDLIBS)

$(B)/tests/test_%: $(B)/tests/test_%.o $(B)/tests/testutil.o $(B)/libcamcal.a
	$(CC) $(ALL_CFLAGS) -o $@ $^ $(CHECK_LIBS) $(LDLIBS)

deps:
	@sh tools/deps.sh

check: deps
	@$(MAKE) --no-print-directory test-run

test-run: $(B)/camcal $(TEST_BIN)
	@set -e; for t in $(TEST_BIN); do echo "== $$t"; CK_DEFAULT_TIMEOUT=120 CK_TIMEOUT_MULTIPLIER=3 ./$$t; done
	@echo "== tests/cli.sh"; sh tests/cli.sh ./$(B)/camcal
	@echo "== tests/hostile.sh"; sh tests/hostile.sh ./$(B)/camcal
	@echo "== tests/interop_opencv.sh"; sh tests/interop_opencv.sh ./$(B)/camcal
	@echo "== tests/install.sh"; if [ "$(INSTALL_TEST)" = no ]; then \
	    echo "skipped: the install test builds its own (unsanitized) library"; \
	else sh tests/install.sh; fi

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

camcal.pc: Makefile FORCE
	printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$(LIBDIR)' 'includedir=$(INCDIR)' '' \
	    'Name: camcal' 'Description: geometric camera calibration' \
	    'Version: 0.1.0' 'Requires: $(PKGS)' \
	    'Cflags: -I$${includedir}' 'Libs: -L$${libdir} -lcamcal -lm' > $@

install: camcal libcamcal.a camcal.pc
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCDIR) \
	    $(DESTDIR)$(PCDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5
	cp camcal $(DESTDIR)$(BINDIR)/camcal
	cp libcamcal.a $(DESTDIR)$(LIBDIR)/libcamcal.a
	cp include/camcal.h $(DESTDIR)$(INCDIR)/camcal.h
	cp camcal.pc $(DESTDIR)$(PCDIR)/camcal.pc
	cp man/camcal.1 $(DESTDIR)$(MANDIR)/man1/camcal.1
	cp man/camcal.5 $(DESTDIR)$(MANDIR)/man5/camcal.5

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/camcal $(DESTDIR)$(LIBDIR)/libcamcal.a \
	    $(DESTDIR)$(INCDIR)/camcal.h $(DESTDIR)$(PCDIR)/camcal.pc \
	    $(DESTDIR)$(MANDIR)/man1/camcal.1 $(DESTDIR)$(MANDIR)/man5/camcal.5

# The benchmark (bench/README.md); not part of check.
$(B)/bench: bench/bench.c tests/testutil.c tests/testutil.h $(HDR) \
            $(B)/libcamcal.a
	@mkdir -p $(B)
	$(CC) $(ALL_CFLAGS) -Itests -o $@ bench/bench.c tests/testutil.c \
	    $(B)/libcamcal.a $(LDLIBS)

bench: deps
	@$(MAKE) --no-print-directory camcal $(B)/bench
	./$(B)/bench --camcal ./camcal --sample data/sample.txt
	python3 bench/compare_opencv.py --camcal ./camcal --bench ./$(B)/bench \
	    data/sample.txt

# libFuzzer targets (clang): make fuzz FUZZ_SECONDS=600
FUZZ_SECONDS = 60
fuzz: deps
	@sh tools/fuzz.sh $(FUZZ_SECONDS)

clean:
	rm -rf build build-san build-fuzz camcal libcamcal.a camcal.pc

FORCE:

.PHONY: all deps check test-run demo sanitize valgrind bench fuzz install uninstall clean
