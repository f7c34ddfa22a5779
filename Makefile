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
# Where the system Python finds the binding: its dist-packages under LIBDIR (Debian's python3
# searches /usr/lib/python3.X/dist-packages and /usr/local/lib/python3.X/dist-packages).
SYSTEM_PYTHON ?= $(firstword $(wildcard /usr/bin/python3) python3)
PYTHON_SITEDIR ?= $(LIBDIR)/$(shell $(SYSTEM_PYTHON) -c 'import sys; print("python%d.%d" % sys.version_info[:2])' 2>/dev/null || echo python3)/dist-packages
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

LIB_SRCS := $(sort $(wildcard src/*.c src/*/*.c src/*/*/*.c))
LIB_OBJS := $(patsubst src/%.c,$(BUILD)/obj/%.o,$(LIB_SRCS))
# A build of the library from the one-file form (check-amalgamation): its one object instead.
ifneq ($(AMALGAMATION_SRC),)
LIB_OBJS := $(BUILD)/obj/dose.o
endif
LIB_HDRS := include/dose.h $(wildcard src/*.h src/*/*.h src/*/*/*.h)

# A test build with one more drive, defined outside src/ (docs/drives.md):
#   make BUILD=build/drive-test DRIVE_EXTRA=tests/drives/linear_actuator.c
# links it into the library (and so into dosesim and the Python binding) after the built-in ones;
# its table must be named dose_drive_ + the file's base name.
DRIVE_EXTRA ?=
ifneq ($(DRIVE_EXTRA),)
LIB_OBJS += $(BUILD)/obj/extra_drive.o
LIB_CFLAGS += -DDOSE_EXTRA_DRIVE=dose_drive_$(basename $(notdir $(DRIVE_EXTRA)))
endif

CLI_SRCS := $(sort $(wildcard cli/*.c))
# dosesim optimize searches with NLopt when pkg-config finds it; without it dosesim is built
# without that command (and says so), so that `make run` works on a bare machine.
HAVE_NLOPT ?= $(shell pkg-config --exists nlopt 2>/dev/null && echo 1)
CLI_CFLAGS := $(if $(HAVE_NLOPT),-DHAVE_NLOPT=1 $(shell pkg-config --cflags nlopt))
CLI_LIBS := $(if $(HAVE_NLOPT),$(shell pkg-config --libs nlopt)) -pthread
ifneq ($(HAVE_NLOPT),1)
$(info dosesim: NLopt not found by pkg-config (Debian: libnlopt-dev); building without 'dosesim optimize')
endif
CLI_OBJS := $(patsubst cli/%.c,$(BUILD)/cli/%.o,$(CLI_SRCS))
DOSESIM := $(if $(CLI_SRCS),$(BUILD)/dosesim)
# dosesim-mpi (mpi/dosesim_mpi.c): dosesim sweep across MPI ranks, built when mpicc is found.
MPICC ?= mpicc
HAVE_MPICC := $(shell command -v $(MPICC) >/dev/null 2>&1 && echo 1)
DOSESIM_MPI := $(if $(HAVE_MPICC),$(BUILD)/dosesim-mpi)

# One test program per area: tests/test_AREA.c -> $(BUILD)/tests/test_AREA.
# Tests link the static library (they may test internals through src/ headers), except
# test_abi, which links the shared library to see exactly what it exports.
TEST_SRCS := $(sort $(wildcard tests/test_*.c))
TEST_BINS := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRCS))
TEST_SUPPORT := $(wildcard tests/support/*.c)
CMOCKA_LIBS := -lcmocka

BENCH_SRCS := $(sort $(wildcard bench/*.c))
BENCH_BINS := $(patsubst bench/%.c,$(BUILD)/bench/%,$(BENCH_SRCS))

.PHONY: fmu fmu-packages
.PHONY: FORCE all lib cli run check check-firmware check-sil check-deps check-c check-scripts check-symbols check-install check-sanitize \
        check-valgrind check-tsan fuzz fuzz-build fuzz-deps fuzz-ode abi-check abi-baseline bench install uninstall clean help check-drive check-one-unit single-file amalgamation check-amalgamation check-no-malloc print-python-sitedir docs-check docs-update

all: lib cli

lib: $(STATIC) $(BUILD)/libdose.so $(BUILD)/$(SONAME)

cli: $(DOSESIM) $(DOSESIM_MPI)

help:
	@echo "make               build $(STATIC), $(SHARED) and the programs"
	@echo "make run           build and run 'dosesim run' on the built-in default design"
	@echo "make check         install missing test packages (as root) and run every test"
	@echo "make check-sanitize  all C tests built with ASan and UBSan"
	@echo "make check-valgrind  all C tests under valgrind"
	@echo "make check-tsan    the threaded tests built with ThreadSanitizer"
	@echo "make fuzz          each libFuzzer target of tests/fuzz for FUZZ_SECONDS=$(FUZZ_SECONDS) (clang)"
	@echo "make fuzz-ode      the fuzz_ode target alone (dose_ode on random problems with roots)"
	@echo "make abi-check     compare the shared library's ABI with abi/ (abidiff)"
	@echo "make abi-baseline  renew the ABI baseline (after an intended ABI change)"
	@echo "make bench         build and run the benchmarks in bench/"
	@echo "make fmu           co-simulation FMUs of every drive: FMI 2.0 $(BUILD)/libdose-DRIVE.fmu,"
	@echo "                   FMI 3.0 $(BUILD)/libdose-DRIVE-fmi3.fmu (docs/fmu.md)"
	@echo "make check-sil     the controller example of examples/sil against the model (CSV in $(BUILD)/sil_response.csv)"
	@echo "make amalgamation  the one-file form: $(BUILD)/dose.c beside include/dose.h (tools/amalgamate.py)"
	@echo "make firmware      Cortex-M7 and M4F images (firmware/); check-firmware, bench-firmware run them in QEMU"
	@echo "make install / uninstall   PREFIX=$(PREFIX) DESTDIR= LIBDIR= INCLUDEDIR= PKGCONFIGDIR= PYTHON_SITEDIR="

# ---- library ---------------------------------------------------------------------------------

$(BUILD)/obj/%.o: src/%.c $(LIB_HDRS) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(LIB_CFLAGS) -c $< -o $@

$(BUILD)/obj/extra_drive.o: $(DRIVE_EXTRA) $(LIB_HDRS) Makefile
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
# dosesim sweep runs designs on threads (cli/study_pool.c): -pthread.
# The CLI's optional parts (NLopt) change its flags: objects built before `make check` installed
# NLopt are rebuilt with it, because they depend on a file that holds the flags.
CLI_FLAGS_FILE := $(BUILD)/cli/flags
$(CLI_FLAGS_FILE): FORCE
	@mkdir -p $(dir $@)
	@echo '$(CLI_CFLAGS) $(CLI_LIBS)' | cmp -s - $@ || echo '$(CLI_CFLAGS) $(CLI_LIBS)' > $@
FORCE:

$(BUILD)/cli/%.o: cli/%.c include/dose.h $(wildcard cli/*.h) Makefile $(CLI_FLAGS_FILE)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(CLI_CFLAGS) -pthread -c $< -o $@

$(BUILD)/dosesim: $(CLI_OBJS) $(STATIC)
	$(CC) $(CFLAGS) $(LDFLAGS) -pthread -o $@ $(CLI_OBJS) $(STATIC) $(CLI_LIBS) -lm

# The MPI program shares every object of dosesim but its main.
$(BUILD)/mpi/dosesim_mpi.o: mpi/dosesim_mpi.c include/dose.h $(wildcard cli/*.h) Makefile $(CLI_FLAGS_FILE)
	@mkdir -p $(dir $@)
	$(MPICC) $(ALL_CFLAGS) $(CLI_CFLAGS) -Icli -pthread -c $< -o $@

$(BUILD)/dosesim-mpi: $(BUILD)/mpi/dosesim_mpi.o $(filter-out $(BUILD)/cli/main.o,$(CLI_OBJS)) $(STATIC)
	$(MPICC) $(CFLAGS) $(LDFLAGS) -pthread -o $@ $^ $(CLI_LIBS) -lm

run: $(DOSESIM)
	$(BUILD)/dosesim run

# ---- tests -----------------------------------------------------------------------------------

$(BUILD)/tests/test_abi: tests/test_abi.c $(BUILD)/libdose.so include/dose.h
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< -L$(BUILD) -Wl,-rpath,'$$ORIGIN/..' -ldose $(CMOCKA_LIBS) -lm

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT) $(STATIC) $(LIB_HDRS) $(wildcard tests/support/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Isrc -Itests/support -pthread $(LDFLAGS) -o $@ $< $(TEST_SUPPORT) $(STATIC) $(CMOCKA_LIBS) -lm

# tests/test_cli_expr compiles the command line's expression reader into itself.
$(BUILD)/tests/test_cli_expr: cli/expr.c cli/expr.h cli/edit_distance.c tests/expr_cases.txt
# tests/test_cli_verdict links the command line's objects it tests.
VERDICT_OBJS := $(addprefix $(BUILD)/cli/,criterion.o diag.o drive.o edit_distance.o escape.o evaluate.o expr.o figures.o requirements.o \
                  settings.o study_log.o study_verdict.o law_table.o quantity.o setting_value.o)
$(BUILD)/tests/test_cli_verdict: tests/test_cli_verdict.c $(VERDICT_OBJS) $(TEST_SUPPORT) $(STATIC)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Icli -Isrc -Itests/support -pthread $(LDFLAGS) -o $@ $< $(VERDICT_OBJS) $(TEST_SUPPORT) \
	    $(STATIC) $(CMOCKA_LIBS) -lm
# The allocation-failure test reaches the library's allocations through link-time wrappers.
ALLOC_WRAP := -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free
$(BUILD)/tests/test_alloc_failure: tests/test_alloc_failure.c $(TEST_SUPPORT) $(STATIC) $(LIB_HDRS) $(wildcard tests/support/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Isrc -Itests/support $(LDFLAGS) $(ALLOC_WRAP) -o $@ $< $(TEST_SUPPORT) $(STATIC) $(CMOCKA_LIBS) -lm

check-deps:
	@PYTHON=$(PYTHON) sh tools/check-deps.sh

# The documents against the program: computed numbers, runnable examples, references (tools/docs_check.py).
DOCS_CHECK_ENV = DOSESIM=$(CURDIR)/$(BUILD)/dosesim DOSE_LIBRARY=$(CURDIR)/$(BUILD)/$(SONAME) \
                 SIL_HOST=$(CURDIR)/$(BUILD)/examples/sil_host
docs-check: all $(BUILD)/examples/sil_host
	@$(DOCS_CHECK_ENV) $(PYTHON) tools/docs_check.py

docs-update: all $(BUILD)/examples/sil_host
	@$(DOCS_CHECK_ENV) $(PYTHON) tools/docs_check.py --update

# Each C test program prints cmocka's summary; the loop goes on after a failure and fails at the end.
# TEST_SKIP: test programs (by name) a wrapper leaves out, e.g. check-valgrind's slowest.
TEST_SKIP ?=
TEST_RUN := $(filter-out $(addprefix $(BUILD)/tests/,$(TEST_SKIP)),$(TEST_BINS))
check-c: $(TEST_BINS)
	@failed=0; for t in $(TEST_RUN); do \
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
	    DOSESIM_MPI=$(if $(DOSESIM_MPI),$(CURDIR)/$(DOSESIM_MPI)) \
	    PYTHONPATH=$(CURDIR)/python $(PYTHON) -m unittest discover -s $$d -t $$d || exit 1; \
	done

# The controller example of examples/sil against the model on the host (the Cortex-M7 image
# runs the same source): its response as CSV in $(BUILD)/sil_response.csv.
SIL_HOST_SRCS := $(sort $(wildcard examples/sil/*.c))
$(BUILD)/examples/sil_host: $(SIL_HOST_SRCS) $(wildcard examples/sil/*.h) $(STATIC) include/dose.h
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Iexamples/sil $(LDFLAGS) -o $@ $(SIL_HOST_SRCS) $(STATIC) -lm

check-sil: $(BUILD)/examples/sil_host
	@echo "== $<"; $< > $(BUILD)/sil_response.csv; rc=$$?; grep '^#' $(BUILD)/sil_response.csv; exit $$rc

check: check-deps
	@$(MAKE) --no-print-directory all
	@$(MAKE) --no-print-directory check-symbols
	@$(MAKE) --no-print-directory check-install
	@$(MAKE) --no-print-directory check-c
	@$(MAKE) --no-print-directory check-scripts
	@$(MAKE) --no-print-directory docs-check
	@$(MAKE) --no-print-directory check-sil
	@$(MAKE) --no-print-directory check-firmware
	@$(MAKE) --no-print-directory check-drive
	@$(MAKE) --no-print-directory check-one-unit
	@$(MAKE) --no-print-directory check-amalgamation
	@$(MAKE) --no-print-directory check-no-malloc

# Every internal name is unique across the library's sources: all of them compile as one
# translation unit (what a single-file form for firmware needs), the test drive included.
check-one-unit:
	@mkdir -p $(BUILD)
	@for f in $(LIB_SRCS) tests/drives/linear_actuator.c; do echo "#include \"$$f\""; done > $(BUILD)/one_unit.c
	$(CC) $(STD) $(WARNINGS) -Werror -Iinclude -Isrc -I. -DDOSE_EXTRA_DRIVE=dose_drive_linear_actuator \
	    -c $(BUILD)/one_unit.c -o $(BUILD)/one_unit.o
	@echo "check-one-unit: the library builds as one translation unit"

# The one-file form (docs/firmware.md): $(BUILD)/dose.c, generated from LIB_SRCS in their order.
AMALGAMATION := $(BUILD)/dose.c
amalgamation: $(AMALGAMATION)

$(AMALGAMATION): tools/amalgamate.py $(LIB_SRCS) $(LIB_HDRS)
	@mkdir -p $(dir $@)
	$(PYTHON) tools/amalgamate.py $@ $(LIB_SRCS)

# In the build of check-amalgamation: the library's one object, compiled without -Isrc (the
# file needs no header but include/dose.h).
ifneq ($(AMALGAMATION_SRC),)
$(BUILD)/obj/dose.o: $(AMALGAMATION_SRC) include/dose.h Makefile
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -fPIC -fvisibility=hidden -c $< -o $@
endif

# The C test suite built and run against the amalgamation's object (libdose.a and libdose.so of
# that one object; tests of internals still take their declarations from src/), and every global
# symbol of that object dose_-prefixed.
AMALG_BUILD := $(BUILD)/amalgamation
check-amalgamation: $(AMALGAMATION)
	@$(MAKE) --no-print-directory BUILD=$(AMALG_BUILD) AMALGAMATION_SRC=$(AMALGAMATION) check-c
	@bad=$$(nm -g --defined-only $(AMALG_BUILD)/obj/dose.o | awk '$$3 !~ /^dose_/ {print $$3}'); \
	if [ -n "$$bad" ]; then echo "check-amalgamation: global symbols without the dose_ prefix:" $$bad; exit 1; fi
	@echo "check-amalgamation: the test suite passed against $(AMALGAMATION); its $$(nm -g --defined-only \
	    $(AMALG_BUILD)/obj/dose.o | wc -l) global symbols are dose_-prefixed"

# DOSE_NO_MALLOC (docs/firmware.md): the whole library (the amalgamation) built with it has no
# reference to an allocator, the printf family, strtod or file I/O (its undefined symbols, nm);
# tests/no_malloc/messages.c prints a table of error messages and numbers read as text, built
# against the default library and against that object: the two outputs must be identical.
NO_MALLOC_DIR := $(BUILD)/no-malloc
NO_MALLOC_FORBIDDEN := ^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|valloc|.*printf.*|strto[dfl].*|ato[fil]|f?open|f?close|fdopen|freopen|fread|fwrite|fputs|fputc|puts|putc|putchar|fgetc|fgets|getc|getchar|ungetc|fflush|fseek|ftell|rewind|perror|remove|rename|tmpfile|setvbuf|read|write|stdin|stdout|stderr|_IO_.*)$$
$(NO_MALLOC_DIR)/dose.o: $(AMALGAMATION) include/dose.h Makefile
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -DDOSE_NO_MALLOC -c $< -o $@

$(NO_MALLOC_DIR)/messages: tests/no_malloc/messages.c $(NO_MALLOC_DIR)/dose.o include/dose.h
	$(CC) $(ALL_CFLAGS) -DDOSE_NO_MALLOC $(LDFLAGS) -o $@ $< $(NO_MALLOC_DIR)/dose.o -lm

$(NO_MALLOC_DIR)/messages_default: tests/no_malloc/messages.c $(STATIC) include/dose.h
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $< $(STATIC) -lm

check-no-malloc: $(NO_MALLOC_DIR)/dose.o $(NO_MALLOC_DIR)/messages $(NO_MALLOC_DIR)/messages_default
	@undefined=$$(nm -u $(NO_MALLOC_DIR)/dose.o | awk '{print $$NF}' | sort -u); \
	echo "check-no-malloc: the DOSE_NO_MALLOC library references only:" $$undefined; \
	bad=$$(echo "$$undefined" | grep -E '$(NO_MALLOC_FORBIDDEN)'); \
	if [ -n "$$bad" ]; then echo "check-no-malloc: DOSE_NO_MALLOC build references" $$bad; exit 1; fi
	@$(NO_MALLOC_DIR)/messages_default > $(NO_MALLOC_DIR)/messages_default.txt
	@$(NO_MALLOC_DIR)/messages > $(NO_MALLOC_DIR)/messages.txt
	@diff $(NO_MALLOC_DIR)/messages_default.txt $(NO_MALLOC_DIR)/messages.txt || \
	    { echo "check-no-malloc: the DOSE_NO_MALLOC build's messages differ from the default build's"; exit 1; }
	@echo "check-no-malloc: $$(wc -l < $(NO_MALLOC_DIR)/messages.txt) messages and numbers identical to the default build's"

# The drive interface proved by a third drive kept in tests/drives/ (docs/drives.md): a test
# build of the library, dosesim and the Python binding with it, run through dose_run_cycle,
# dosesim params/run/compare and Python.
DRIVE_BUILD := $(BUILD)/drive-test
check-drive:
	@$(MAKE) --no-print-directory BUILD=$(DRIVE_BUILD) DRIVE_EXTRA=tests/drives/linear_actuator.c \
	    all $(DRIVE_BUILD)/tests/drives/test_linear_actuator
	@echo "== $(DRIVE_BUILD)/tests/drives/test_linear_actuator"; $(TEST_WRAPPER) ./$(DRIVE_BUILD)/tests/drives/test_linear_actuator
	@echo "== tests/drives"; DOSE_LIBRARY=$(CURDIR)/$(DRIVE_BUILD)/$(SONAME) DOSESIM=$(CURDIR)/$(DRIVE_BUILD)/dosesim \
	    PYTHONPATH=$(CURDIR)/python $(PYTHON) -m unittest discover -s tests/drives -t tests/drives

SAN_FLAGS := -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
check-sanitize: check-deps
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/sanitize CFLAGS="$(SAN_FLAGS)" \
	    LDFLAGS="-fsanitize=address,undefined" check-c

check-valgrind:
	@PYTHON=$(PYTHON) sh tools/check-deps.sh valgrind
	@$(MAKE) --no-print-directory BUILD=$(BUILD)/valgrind CFLAGS="-O1 -g" TEST_SKIP="$(VALGRIND_SKIP)" \
	    TEST_WRAPPER="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect" check-c

# test_model_stiff takes 50 times its native time under valgrind (5 of CI's minutes) and runs under
# ASan and UBSan in check-sanitize; `make check-valgrind VALGRIND_SKIP=` runs it too.
VALGRIND_SKIP ?= test_model_stiff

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

# One target alone, as `make fuzz` runs it: dose_ode on random small problems with roots
# (tests/fuzz/fuzz_ode.c; docs/ode.md, "Fuzzing").
fuzz-ode: FUZZ_BINS := $(BUILD)/fuzz/fuzz_ode
fuzz-ode: fuzz

# ---- threads ---------------------------------------------------------------------------------

# The tests that run models in threads (with hooks and observers), built with ThreadSanitizer:
# any data race fails them.
TSAN_TESTS := test_model_threads test_api_interrupt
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
	abidiff --headers-dir2 include --no-added-syms --suppressions abi/size_versioned.suppr $(ABI_BASELINE) $(SHARED) || \
	    { rc=$$?; if [ $$((rc & 12)) -ne 0 ]; then echo "ABI differs from $(ABI_BASELINE)"; exit 1; fi; }
	@echo "ABI compatible with $(ABI_BASELINE)"

abi-baseline: $(SHARED)
	@mkdir -p abi
	abidw --headers-dir include --no-corpus-path --no-comp-dir-path --out-file $(ABI_BASELINE) $(SHARED)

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

# ---- FMUs (docs/fmu.md) -----------------------------------------------------------------------

# One FMU per drive of the library and FMI version: the FMI layer of fmu/ over the static
# library, in a shared object that exports only the fmi2 (fmi3) functions (fmu/fmi2.map,
# fmu/fmi3.map); modelDescription.xml written by fmu/model_description from the parameter table;
# sources/ to build it elsewhere (cc -I sources; FMI 3.0: sources/buildDescription.xml). The
# drives are the library's own: `make fmu` asks the generator for them (model_description drives,
# through dose_drive_count) and builds the FMUs of each in a second make (fmu-packages).
FMU_DIR := $(BUILD)/fmu
FMU_TOOL := $(FMU_DIR)/model_description
FMU_STAMP := $(FMU_DIR)/fmus.stamp
FMU_DRIVES ?=
FMUS := $(patsubst %,$(BUILD)/libdose-%.fmu,$(FMU_DRIVES))
FMUS3 := $(patsubst %,$(BUILD)/libdose-%-fmi3.fmu,$(FMU_DRIVES))
FMU_HDRS := $(wildcard fmu/*.h)
FMU_COMMON_OBJS := $(FMU_DIR)/obj/instance.o $(FMU_DIR)/obj/variables.o
FMU_LIB_SOURCES := $(patsubst src/%,%,$(LIB_SRCS))
define fmu_for_each_drive
	+@drives=$$($(FMU_TOOL) drives) || exit 1; \
	    $(MAKE) --no-print-directory fmu-packages FMU_DRIVES="$$(echo $$drives)"
endef

fmu: $(FMU_TOOL) $(STATIC)
	$(fmu_for_each_drive)
	@touch $(FMU_STAMP)

# what the FMUs' tests need: every FMU up to date
$(FMU_STAMP): $(FMU_TOOL) $(STATIC) $(wildcard fmu/*) $(LIB_HDRS) LICENSE Makefile
	$(fmu_for_each_drive)
	@touch $@

fmu-packages: $(FMUS) $(FMUS3)

$(FMU_DIR)/obj/%.o: fmu/%.c $(FMU_HDRS) include/dose.h Makefile
	@mkdir -p $(dir $@)
	$(CC) $(LIB_CFLAGS) -c $< -o $@

$(FMU_DIR)/%/fmu_drive.h: Makefile
	@mkdir -p $(dir $@)
	printf '/* The drive of this FMU (written by make fmu). */\n#define DOSE_FMU_DRIVE_NAME "%s"\n' "$*" > $@

$(FMU_DIR)/%/fmi2.o: fmu/fmi2.c $(FMU_DIR)/%/fmu_drive.h $(FMU_HDRS) include/dose.h Makefile
	$(CC) $(LIB_CFLAGS) -I$(FMU_DIR)/$* -c $< -o $@

$(FMU_DIR)/%/fmi3.o: fmu/fmi3.c $(FMU_DIR)/%/fmu_drive.h $(FMU_HDRS) include/dose.h Makefile
	$(CC) $(LIB_CFLAGS) -I$(FMU_DIR)/$* -c $< -o $@

$(FMU_TOOL): fmu/model_description.c fmu/units.c fmu/variables.c fmu/instance.c $(FMU_HDRS) $(STATIC)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ fmu/model_description.c fmu/units.c fmu/variables.c fmu/instance.c $(STATIC) -lm

# $(call fmu_package,PACKAGE_DIR,DRIVE,FMI_FILE,PLATFORM): the binary, sources/ and documentation/
define fmu_package
	@rm -rf $(1) && mkdir -p $(1)/binaries/$(4) $(1)/sources/fmu $(1)/documentation
	$(CC) $(CFLAGS) $(LDFLAGS) -shared -Wl,--version-script=fmu/$(3).map -Wl,--no-undefined \
	    -o $(1)/binaries/$(4)/libdose_$(2).so $(FMU_DIR)/$(2)/$(3).o $(FMU_COMMON_OBJS) $(STATIC) -lm
	@for f in $(LIB_SRCS) $(filter src/%,$(LIB_HDRS)); do \
	    mkdir -p $(1)/sources/$$(dirname $${f#src/}) && cp $$f $(1)/sources/$${f#src/}; done
	cp include/dose.h $(1)/sources/dose.h
	cp fmu/$(3).c fmu/$(3)_api.h fmu/instance.c fmu/instance.h fmu/variables.c fmu/variables.h \
	    $(FMU_DIR)/$(2)/fmu_drive.h $(1)/sources/fmu/
	cp LICENSE $(1)/documentation/LICENSE.txt
endef

# $(call fmu_zip,PACKAGE_DIR,TARGET)
define fmu_zip
	@command -v zip >/dev/null || { echo "make fmu needs zip (apt-get install zip)"; exit 1; }
	rm -f $(2) && cd $(1) && zip -q -r -X $(abspath $(2)) modelDescription.xml binaries sources documentation
endef

$(BUILD)/libdose-%.fmu: $(FMU_DIR)/%/fmi2.o $(FMU_COMMON_OBJS) $(STATIC) $(FMU_TOOL) fmu/fmi2.map $(LIB_HDRS)
	$(call fmu_package,$(FMU_DIR)/$*/fmi2,$*,fmi2,linux64)
	$(FMU_TOOL) fmi2 $* $(FMU_LIB_SOURCES) fmu/fmi2.c fmu/instance.c fmu/variables.c \
	    > $(FMU_DIR)/$*/fmi2/modelDescription.xml
	$(call fmu_zip,$(FMU_DIR)/$*/fmi2,$@)

$(BUILD)/libdose-%-fmi3.fmu: $(FMU_DIR)/%/fmi3.o $(FMU_COMMON_OBJS) $(STATIC) $(FMU_TOOL) fmu/fmi3.map $(LIB_HDRS)
	$(call fmu_package,$(FMU_DIR)/$*/fmi3,$*,fmi3,x86_64-linux)
	$(FMU_TOOL) fmi3 $* > $(FMU_DIR)/$*/fmi3/modelDescription.xml
	$(FMU_TOOL) build $* $(FMU_LIB_SOURCES) fmu/fmi3.c fmu/instance.c fmu/variables.c \
	    > $(FMU_DIR)/$*/fmi3/sources/buildDescription.xml
	$(call fmu_zip,$(FMU_DIR)/$*/fmi3,$@)

# The project's FMI importers (tests/test_fmu.c, tests/test_fmu3.c) drive the FMUs.
$(BUILD)/tests/test_fmu $(BUILD)/tests/test_fmu3: $(FMU_STAMP)

# ---- firmware: Cortex-M images under QEMU (firmware/firmware.mk) -------------------------------

include firmware/firmware.mk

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
	$(if $(DOSESIM_MPI),install -m 755 $(DOSESIM_MPI) $(DESTDIR)$(BINDIR)/dosesim-mpi)
	$(if $(wildcard docs/dosesim.1),install -d $(DESTDIR)$(MANDIR)/man1 && install -m 644 docs/dosesim.1 $(DESTDIR)$(MANDIR)/man1/dosesim.1)
	install -d $(DESTDIR)$(PYTHON_SITEDIR)/dosing
	install -m 644 python/dosing/*.py $(DESTDIR)$(PYTHON_SITEDIR)/dosing/

print-python-sitedir:
	@echo $(PYTHON_SITEDIR)

uninstall:
	rm -f $(DESTDIR)$(INCLUDEDIR)/dose.h $(DESTDIR)$(LIBDIR)/libdose.a \
	    $(DESTDIR)$(LIBDIR)/$(notdir $(SHARED)) $(DESTDIR)$(LIBDIR)/$(SONAME) \
	    $(DESTDIR)$(LIBDIR)/libdose.so $(DESTDIR)$(PKGCONFIGDIR)/dose.pc \
	    $(DESTDIR)$(BINDIR)/dosesim $(DESTDIR)$(BINDIR)/dosesim-mpi $(DESTDIR)$(MANDIR)/man1/dosesim.1
	rm -rf $(DESTDIR)$(PYTHON_SITEDIR)/dosing

clean:
	rm -rf $(BUILD)
