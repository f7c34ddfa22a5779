# libdose - GNU make build. `make help` lists the targets.

# The version lives in include/dose.h only.
version_part = $(shell sed -n 's/^\#define DOSE_VERSION_$(1) \([0-9]*\).*/\1/p' include/dose.h)
VERSION_MAJOR := $(call version_part,MAJOR)
VERSION_MINOR := $(call version_part,MINOR)
VERSION_PATCH := $(call version_part,PATCH)
VERSION := $(VERSION_MAJOR).$(VERSION_MINOR).$(VERSION_PATCH)

PREFIX ?= /usr/local
EXEC_PREFIX ?= $(PREFIX)
BINDIR ?= $(EXEC_PREFIX)/bin
LIBDIR ?= $(EXEC_PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
MANDIR ?= $(PREFIX)/share/man
DESTDIR ?=

CC ?= cc
# The first python3 that has numpy (a pyenv shim may shadow the system one that apt serves).
PYTHON ?= $(firstword $(foreach p,python3 /usr/bin/python3,$(shell $(p) -c "import numpy" >/dev/null 2>&1 && echo $(p))) python3)
BUILD ?= build
CFLAGS ?= -O2 -g
WARNINGS := -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion \
            -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wformat=2 -Wundef
# CI builds with WERROR=1: every warning fails the build.
ifeq ($(WERROR),1)
WARNINGS += -Werror
endif
STD := -std=c99 -D_POSIX_C_SOURCE=200809L
ALL_CFLAGS := $(STD) $(WARNINGS) $(CFLAGS) -Iinclude
LIB_CFLAGS := $(ALL_CFLAGS) -fPIC -fvisibility=hidden -Isrc
LDLIBS_LIB := -lm

SONAME := libdose.so.$(VERSION_MAJOR)
SHARED := $(BUILD)/libdose.so.$(VERSION)
STATIC := $(BUILD)/libdose.a
MAP := src/libdose.map

LIB_SRCS := $(sort $(wildcard src/*.c src/*/*.c))
LIB_OBJS := $(patsubst src/%.c,$(BUILD)/obj/%.o,$(LIB_SRCS))
LIB_HDRS := include/dose.h $(wildcard src/*.h src/*/*.h)

CLI_SRCS := $(sort $(wildcard cli/*.c))
CLI_OBJS := $(patsubst cli/%.c,$(BUILD)/cli/%.o,$(CLI_SRCS))
DOSESIM := $(if $(CLI_SRCS),$(BUILD)/dosesim)

# One test program per area: tests/test_AREA.c -> $(BUILD)/tests/test_AREA.
# Tests link the static library (they may test internals through src/ headers), except
# test_abi, which links the shared library to see exactly what it exports.
TEST_SRCS := $(sort $(wildcard tests/test_*.c))
TEST_BINS := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRCS))
TEST_SUPPORT := $(wildcard tests/support/*.c)
CMOCKA_LIBS := -lcmocka

BENCH_SRCS := $(sort $(wildcard bench/*.c))
BENCH_BINS := $(patsubst bench/%.c,$(BUILD)/bench/%,$(BENCH_SRCS))

.PHONY: all lib cli run check check-deps check-c check-scripts check-symbols check-install check-sanitize \
        check-valgrind check-tsan fuzz fuzz-build fuzz-deps abi-check abi-baseline bench install uninstall clean help single-file

all: lib cli

lib: $(STATIC) $(BUILD)/libdose.so $(BUILD)/$(SONAME)

cli: $(DOSESIM)

help:
	@echo "make               build $(STATIC), $(SHARED) and the programs"
	@echo "make run           build and run 'dosesim run' on the built-in default design"
	@echo "make check         install missing test packages (as root) and run every test"
	@echo "make check-sanitize  all C tests built with ASan and UBSan"
	@echo "make check-valgrind  all C tests under valgrind"
	@echo "make check-tsan    the threaded tests built with ThreadSanitizer"
	@echo "make fuzz          each libFuzzer target of tests/fuzz for FUZZ_SECONDS=$(FUZZ_SECONDS) (clang)"
	@echo "make abi-check     compare the shared library's ABI with abi/ (abidiff)"
	@echo "make abi-baseline  renew the ABI baseline (after an intended ABI change)"
	@echo "make bench         build and run the benchmarks in bench/"
	@echo "make install / uninstall   PREFIX=$(PREFIX) DESTDIR= LIBDIR= INCLUDEDIR= PKGCONFIGDIR="

# ---- library ---------------------------------------------------------------------------------

$(BUILD)/obj/%.o: src/%.c $(LIB_HDRS) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(LIB_CFLAGS) -c $< -o $@

$(STATIC): $(LIB_OBJS)
	@rm -f $@
	$(AR) rcs $@ $^

$(SHARED): $(LIB_OBJS) $(MAP)
	$(CC) $(CFLAGS) $(LDFLAGS) -shared -Wl,-soname,$(SONAME) -Wl,--version-script=$(MAP) \
	    -Wl,--no-undefined -o $@ $(LIB_OBJS) $(LDLIBS_LIB)

$(BUILD)/$(SONAME): $(SHARED)
	ln -sf $(notdir $(SHARED)) $@

$(BUILD)/libdose.so: $(BUILD)/$(SONAME)
	ln -sf $(SONAME) $@

# ---- command line ----------------------------------------------------------------------------

# dosesim sees only the public header (no -Isrc), and links the static library so that it runs
# from the build tree and once installed without a library search path.
$(BUILD)/cli/%.o: cli/%.c include/dose.h $(wildcard cli/*.h) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/dosesim: $(CLI_OBJS) $(STATIC)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(CLI_OBJS) $(STATIC) -lm

run: $(DOSESIM)
	$(BUILD)/dosesim run

# ---- tests -----------------------------------------------------------------------------------

$(BUILD)/tests/test_abi: tests/test_abi.c $(BUILD)/libdose.so include/dose.h
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< -L$(BUILD) -Wl,-rpath,'$$ORIGIN/..' -ldose $(CMOCKA_LIBS) -lm

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT) $(STATIC) $(LIB_HDRS) $(wildcard tests/support/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Isrc -Itests/support -pthread $(LDFLAGS) -o $@ $< $(TEST_SUPPORT) $(STATIC) $(CMOCKA_LIBS) -lm

# The allocation-failure test reaches the library's allocations through link-time wrappers.
ALLOC_WRAP := -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free
$(BUILD)/tests/test_alloc_failure: tests/test_alloc_failure.c $(TEST_SUPPORT) $(STATIC) $(LIB_HDRS) $(wildcard tests/support/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Isrc -Itests/support $(LDFLAGS) $(ALLOC_WRAP) -o $@ $< $(TEST_SUPPORT) $(STATIC) $(CMOCKA_LIBS) -lm

check-deps:
	@PYTHON=$(PYTHON) sh tools/check-deps.sh

# Each C test program prints cmocka's summary; the loop goes on after a failure and fails at the end.
check-c: $(TEST_BINS)
	@failed=0; for t in $(TEST_BINS); do \
	    echo "== $$t"; $(TEST_WRAPPER) ./$$t || failed=$$((failed + 1)); \
	done; \
	if [ $$failed -ne 0 ]; then echo "$$failed C test program(s) failed"; exit 1; fi

check-symbols: lib
	@sh tools/check-symbols.sh $(SHARED) $(MAP) include/dose.h

check-install: all
	@MAKE=$(MAKE) sh tools/check-install.sh

# Python and command-line tests (tests/python, tests/cli), run with the standard unittest runner.
SCRIPT_TEST_DIRS := $(wildcard tests/python tests/cli)
check-scripts: all
	@for d in $(SCRIPT_TEST_DIRS); do \
	    echo "== $$d"; \
	    DOSE_LIBRARY=$(CURDIR)/$(BUILD)/$(SONAME) DOSESIM=$(CURDIR)/$(BUILD)/dosesim \
	    PYTHONPATH=$(CURDIR)/python $(PYTHON) -m unittest discover -s $$d -t $$d || exit 1; \
	done

check: check-deps
	@$(MAKE) --no-print-directory all
	@$(MAKE) --no-print-directory check-symbols
	@$(MAKE) --no-print-directory check-install
	@$(MAKE) --no-print-directory check-c
	@$(MAKE) --no-print-directory check-scripts

SAN_FLAGS := -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
check-sanitize: check-deps
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/sanitize CFLAGS="$(SAN_FLAGS)" \
	    LDFLAGS="-fsanitize=address,undefined" check-c

check-valgrind:
	@PYTHON=$(PYTHON) sh tools/check-deps.sh valgrind
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/valgrind CFLAGS="-O1 -g" \
	    TEST_WRAPPER="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect" check-c

# ---- fuzzing ---------------------------------------------------------------------------------

# libFuzzer targets in tests/fuzz/ (docs/testing.md): the library and the command line's sources
# built again with clang's sanitizers and coverage. `make fuzz` runs each target for FUZZ_SECONDS
# on a copy of its committed seeds (tests/fuzz/corpus/TARGET, read only) in build/fuzz/corpus;
# a crash or a finding stops it and leaves the input as build/fuzz/crash-*. (stdout is closed;
# stderr, where the targets and the sanitizers report, goes to build/fuzz/TARGET.log.)
FUZZ_CC ?= clang
FUZZ_SECONDS ?= 60
FUZZ_FLAGS := -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_SRCS := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_BINS := $(patsubst tests/fuzz/%.c,$(BUILD)/fuzz/%,$(FUZZ_SRCS))
FUZZ_LIB_OBJS := $(patsubst src/%.c,$(BUILD)/fuzz/obj/%.o,$(LIB_SRCS))
FUZZ_CLI_OBJS := $(patsubst cli/%.c,$(BUILD)/fuzz/cli/%.o,$(filter-out cli/main.c,$(CLI_SRCS)))

$(BUILD)/fuzz/obj/%.o: src/%.c $(LIB_HDRS) Makefile
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(STD) $(WARNINGS) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -Iinclude -Isrc -c $< -o $@

$(BUILD)/fuzz/cli/%.o: cli/%.c include/dose.h $(wildcard cli/*.h) Makefile
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(STD) $(WARNINGS) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -Iinclude -c $< -o $@

$(BUILD)/fuzz/%: tests/fuzz/%.c $(FUZZ_LIB_OBJS) $(FUZZ_CLI_OBJS) include/dose.h $(wildcard cli/*.h)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(STD) $(WARNINGS) $(FUZZ_FLAGS) -fsanitize=fuzzer -Iinclude -Icli -o $@ $< $(FUZZ_CLI_OBJS) \
	    $(FUZZ_LIB_OBJS) -lm

fuzz-deps:
	@PYTHON=$(PYTHON) FUZZ_CC=$(FUZZ_CC) sh tools/check-deps.sh fuzz

fuzz-build: fuzz-deps
	@$(MAKE) --no-print-directory $(FUZZ_BINS)

fuzz: fuzz-build
	@for b in $(FUZZ_BINS); do t=$$(basename $$b); mkdir -p $(BUILD)/fuzz/corpus/$$t; \
	    echo "== $$t, $(FUZZ_SECONDS) s"; \
	    ./$$b -max_total_time=$(FUZZ_SECONDS) -timeout=30 -rss_limit_mb=2048 -close_fd_mask=1 \
	        -print_final_stats=1 -artifact_prefix=$(BUILD)/fuzz/ $(BUILD)/fuzz/corpus/$$t tests/fuzz/corpus/$$t \
	        >$(BUILD)/fuzz/$$t.log 2>&1; rc=$$?; \
	    grep -E "^#[0-9]+[[:space:]]*DONE|^stat::(number_of_executed_units|peak_rss_mb)" $(BUILD)/fuzz/$$t.log; \
	    if [ $$rc -ne 0 ]; then tail -n 60 $(BUILD)/fuzz/$$t.log; \
	        echo "fuzz: $$t failed (the input is in $(BUILD)/fuzz/, the log $(BUILD)/fuzz/$$t.log)"; exit 1; fi; \
	done

# ---- threads ---------------------------------------------------------------------------------

# The tests that run models in threads (with hooks and observers), built with ThreadSanitizer:
# any data race fails them.
TSAN_TESTS := test_model_threads
check-tsan:
	@PYTHON=$(PYTHON) sh tools/check-deps.sh tsan
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/tsan CFLAGS="-O1 -g -fsanitize=thread -fno-omit-frame-pointer" \
	    LDFLAGS="-fsanitize=thread" $(patsubst %,$(BUILD)/tsan/tests/%,$(TSAN_TESTS))
	@for t in $(TSAN_TESTS); do echo "== $$t (ThreadSanitizer)"; \
	    TSAN_OPTIONS="halt_on_error=1 exitcode=66" ./$(BUILD)/tsan/tests/$$t || exit 1; done

# ---- ABI -------------------------------------------------------------------------------------

ABI_BASELINE := abi/$(SONAME).abi
abi-check: $(SHARED)
	@command -v abidiff >/dev/null || { echo "abi-check needs abidiff (apt-get install abigail-tools)"; exit 1; }
	abidiff --headers-dir2 include --no-added-syms $(ABI_BASELINE) $(SHARED) || \
	    { rc=$$?; if [ $$((rc & 12)) -ne 0 ]; then echo "ABI differs from $(ABI_BASELINE)"; exit 1; fi; }
	@echo "ABI compatible with $(ABI_BASELINE)"

abi-baseline: $(SHARED)
	@mkdir -p abi
	abidw --headers-dir include --no-corpus-path --out-file $(ABI_BASELINE) $(SHARED)

# ---- benchmarks ------------------------------------------------------------------------------

# A comparison against SUNDIALS is compiled only when its headers are installed.
HAVE_SUNDIALS := $(shell printf '\#include <sundials/sundials_types.h>\n' | $(CC) -E -x c - >/dev/null 2>&1 && echo 1)
BENCH_CFLAGS := $(if $(HAVE_SUNDIALS),-DHAVE_SUNDIALS=1)
BENCH_LIBS := $(if $(HAVE_SUNDIALS),-lsundials_arkode -lsundials_cvode -lsundials_nvecserial -lsundials_sunmatrixdense -lsundials_sunlinsoldense)

$(BUILD)/bench/%: bench/%.c $(STATIC) $(LIB_HDRS) $(wildcard bench/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(STD) -O2 -g -Iinclude -Isrc $(BENCH_CFLAGS) -o $@ $< $(STATIC) $(BENCH_LIBS) -lm

bench: $(BENCH_BINS)
	@for b in $(BENCH_BINS); do echo "== $$b"; ./$$b || exit 1; done

# ---- install ---------------------------------------------------------------------------------

$(BUILD)/dose.pc: pkgconfig/dose.pc.in Makefile include/dose.h
	@mkdir -p $(BUILD)
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$(LIBDIR)|g' -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|g' \
	    -e 's|@VERSION@|$(VERSION)|g' $< > $@

install: all $(BUILD)/dose.pc
	install -d $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(PKGCONFIGDIR)
	install -m 644 include/dose.h $(DESTDIR)$(INCLUDEDIR)/dose.h
	install -m 644 $(STATIC) $(DESTDIR)$(LIBDIR)/libdose.a
	install -m 755 $(SHARED) $(DESTDIR)$(LIBDIR)/$(notdir $(SHARED))
	ln -sf $(notdir $(SHARED)) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libdose.so
	install -m 644 $(BUILD)/dose.pc $(DESTDIR)$(PKGCONFIGDIR)/dose.pc
	$(if $(DOSESIM),install -d $(DESTDIR)$(BINDIR) && install -m 755 $(DOSESIM) $(DESTDIR)$(BINDIR)/dosesim)
	$(if $(wildcard docs/dosesim.1),install -d $(DESTDIR)$(MANDIR)/man1 && install -m 644 docs/dosesim.1 $(DESTDIR)$(MANDIR)/man1/dosesim.1)

uninstall:
	rm -f $(DESTDIR)$(INCLUDEDIR)/dose.h $(DESTDIR)$(LIBDIR)/libdose.a \
	    $(DESTDIR)$(LIBDIR)/$(notdir $(SHARED)) $(DESTDIR)$(LIBDIR)/$(SONAME) \
	    $(DESTDIR)$(LIBDIR)/libdose.so $(DESTDIR)$(PKGCONFIGDIR)/dose.pc \
	    $(DESTDIR)$(BINDIR)/dosesim $(DESTDIR)$(MANDIR)/man1/dosesim.1

clean:
	rm -rf $(BUILD)
