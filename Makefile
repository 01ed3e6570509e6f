# cohesim: non-recursive build. `make` builds build/dem and build/sweep; `make test` runs every test;
# `make bench` runs the benchmarks (timing lives only there). SANITIZE=address,undefined adds sanitizers
# (UBSan fatal: -fno-sanitize-recover=all), WERROR=1 (set by CI) turns warnings into errors. `make test-unit`
# runs the C unit-test binaries only; `make test-asan` runs them (and a few cheap integration tests) built
# with AddressSanitizer + UBSan in build-asan.
#
# Layout (wildcards, so a new module needs no Makefile edit):
#   solver/*.c        -> build/solver/*.o ; build/dem links all of them (solver/main.c has main()).
#   orchestrator/*.c  -> build/orch/*.o   ; build/sweep links all of them (orchestrator/main.c has main()).
#   tests/solver/test_*.c -> build/tests/test_*, linked with the solver objects except main.o.
#   tests/orch/test_*.c   -> build/tests/otest_*, linked with the orchestrator objects except main.o.
#   tests/*/test_*.sh     shell tests, run by tests/run.sh.

CC      ?= cc
OPT     ?= -O3 -march=native
CSTD    := -std=c11 -D_GNU_SOURCE -fopenmp -fno-math-errno
WARN    := -Wall -Wextra -Wshadow -Wpointer-arith -Wstrict-prototypes -Wmissing-prototypes -Wvla
ifeq ($(WERROR),1)
WARN    += -Werror
endif
ifneq ($(SANITIZE),)
SANFLAGS := -fsanitize=$(SANITIZE) -fno-sanitize-recover=all -fno-omit-frame-pointer -g
OPT      := -O1 -march=native
endif
BUILD   ?= build

PKGS    := hdf5 sqlite3 yaml-0.1
# Debian's HDF5 has no hdf5.pc for the serial flavour under that name on every release; fall back.
HDF5_CFLAGS := $(shell pkg-config --cflags hdf5-serial 2>/dev/null || pkg-config --cflags hdf5 2>/dev/null || echo -I/usr/include/hdf5/serial)
HDF5_LIBS   := $(shell pkg-config --libs hdf5-serial 2>/dev/null || pkg-config --libs hdf5 2>/dev/null || echo -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5)
YAML_CFLAGS := $(shell pkg-config --cflags yaml-0.1)
YAML_LIBS   := $(shell pkg-config --libs yaml-0.1)
SQL_CFLAGS  := $(shell pkg-config --cflags sqlite3)
SQL_LIBS    := $(shell pkg-config --libs sqlite3)

GIT_VERSION := $(shell git describe --always --dirty 2>/dev/null || echo unknown)
VERSION     := 0.1.0
# Provenance (version, git commit, compiler, flags) lives in a generated header that is rewritten only when its
# text changes (each commit or flag change), so the binaries never report a stale commit; only the objects
# listed in PROV_OBJS include it (-include), so a commit recompiles those few files and nothing else.
PROV_H    := $(BUILD)/provenance.h
PROV_TEXT := \#define COHESIM_VERSION "$(VERSION)"\n\#define COHESIM_GIT "$(GIT_VERSION)"\n\#define COHESIM_CC "$(shell $(CC) --version | head -1)"\n\#define COHESIM_CFLAGS "$(OPT) $(SANFLAGS)"\n
PROV_OBJS := $(addprefix $(BUILD)/solver/,checkpoint.o main.o params.o run.o) \
             $(addprefix $(BUILD)/orch/,db.o aggregate.o main.o jobs.o)
PROVENANCE = $(if $(filter $@,$(PROV_OBJS)),-include $(PROV_H))

CFLAGS_ALL := $(CSTD) $(OPT) $(WARN) $(SANFLAGS) -MMD -MP -Isolver -Iorchestrator -Itests \
              $(HDF5_CFLAGS) $(YAML_CFLAGS) $(SQL_CFLAGS) $(CFLAGS)
LDLIBS_SOLVER := $(HDF5_LIBS) $(YAML_LIBS) -lm -fopenmp
LDLIBS_ORCH   := $(SQL_LIBS) $(YAML_LIBS) $(HDF5_LIBS) -lm

SOLVER_SRC := $(wildcard solver/*.c)
SOLVER_OBJ := $(SOLVER_SRC:solver/%.c=$(BUILD)/solver/%.o)
SOLVER_LIB := $(filter-out $(BUILD)/solver/main.o,$(SOLVER_OBJ))
ORCH_SRC   := $(wildcard orchestrator/*.c)
ORCH_OBJ   := $(ORCH_SRC:orchestrator/%.c=$(BUILD)/orch/%.o) $(BUILD)/solver/measure.o $(BUILD)/solver/alloc.o # aggregate: dem's yield point; both: allocation
ORCH_LIB   := $(filter-out $(BUILD)/orch/main.o,$(ORCH_OBJ))
TEST_SRC   := $(wildcard tests/solver/test_*.c)
TEST_BIN   := $(TEST_SRC:tests/solver/%.c=$(BUILD)/tests/%)
OTEST_SRC  := $(wildcard tests/orch/test_*.c)
OTEST_BIN  := $(OTEST_SRC:tests/orch/test_%.c=$(BUILD)/tests/otest_%)

BINS := $(BUILD)/dem
ifneq ($(ORCH_SRC),)
BINS += $(BUILD)/sweep
endif

.PHONY: all test test-unit test-asan bench fuzz clean format FORCE
all: $(BINS) $(TEST_BIN) $(OTEST_BIN)

$(PROV_H): FORCE
	@mkdir -p $(@D)
	@printf '$(PROV_TEXT)' >$@.tmp; if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv -f $@.tmp $@; fi
$(PROV_OBJS): $(PROV_H)
FORCE:

$(BUILD)/solver/%.o: solver/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_ALL) $(PROVENANCE) -c $< -o $@
$(BUILD)/orch/%.o: orchestrator/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_ALL) $(PROVENANCE) -c $< -o $@
$(BUILD)/tests/%.o: tests/solver/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_ALL) -c $< -o $@
$(BUILD)/tests/o_%.o: tests/orch/%.c
	@mkdir -p $(@D)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(BUILD)/dem: $(SOLVER_OBJ)
	$(CC) $(OPT) $(SANFLAGS) $^ -o $@ $(LDLIBS_SOLVER)
$(BUILD)/sweep: $(ORCH_OBJ)
	$(CC) $(OPT) $(SANFLAGS) $^ -o $@ $(LDLIBS_ORCH)
$(BUILD)/tests/test_%: $(BUILD)/tests/test_%.o $(SOLVER_LIB)
	$(CC) $(OPT) $(SANFLAGS) $^ -o $@ $(LDLIBS_SOLVER)
$(BUILD)/tests/otest_%: $(BUILD)/tests/o_test_%.o $(ORCH_LIB)
	$(CC) $(OPT) $(SANFLAGS) $^ -o $@ $(LDLIBS_ORCH)

# The whole suite: unit binaries, then shell tests; ends with "N passed, N failed".
test: all
	@bash tests/run.sh $(BUILD)

# The C unit-test binaries only (build/tests/test_* and otest_*, no shell tests), plus the shell tests listed
# in UNIT_SHELL_TESTS (none by default); logs in $(BUILD)/test-logs, summed as tests/run.sh sums them.
UNIT_SHELL_TESTS ?=
test-unit: all
	@mkdir -p $(BUILD)/test-logs; p=0; f=0; root=$$(pwd); b=$$(cd $(BUILD) && pwd); \
	for t in $(TEST_BIN) $(OTEST_BIN) $(UNIT_SHELL_TESTS); do \
	    n=$$(basename $$t .sh); log=$(BUILD)/test-logs/$$n.log; s=$$(date +%s); \
	    case $$t in *.sh) BUILD=$$b COHESIM_ROOT=$$root bash $$t >$$log 2>&1 ;; *) $$t >$$log 2>&1 ;; esac; rc=$$?; \
	    line=$$(grep -E '^[0-9]+ passed, [0-9]+ failed' $$log | tail -1); \
	    tp=$$(echo "$$line" | sed -nE 's/^([0-9]+) passed.*/\1/p'); tf=$$(echo "$$line" | sed -nE 's/^[0-9]+ passed, ([0-9]+) failed.*/\1/p'); \
	    tp=$${tp:-0}; tf=$${tf:-0}; if [ -z "$$line" ] || { [ $$rc -ne 0 ] && [ $$tf -eq 0 ]; }; then tf=$$((tf + 1)); fi; \
	    printf '%-40s %4d passed %3d failed  (%ds)\n' $$n $$tp $$tf $$(( $$(date +%s) - s )); \
	    if [ $$tf -ne 0 ]; then grep -E '^FAIL|ERROR|runtime error|Sanitizer' $$log | head -20 | sed 's/^/    /'; fi; \
	    p=$$((p + tp)); f=$$((f + tf)); \
	done; echo "$$p passed, $$f failed"; [ $$f -eq 0 ]

# test-unit built with AddressSanitizer and UBSan (fatal) in ASAN_BUILD, LeakSanitizer on (suppressions:
# tests/lsan.supp, HDF5's own leaks). The shell tests below drive the sanitized dem and sweep through their
# error paths (bad input, damaged checkpoints, a full disk, a sweep end to end with the fake solver) and are
# cheap enough under ASan; together 9.3 min wall (5 min of CPU) on 2 cores at load 4, serial build included.
ASAN_BUILD ?= build-asan
ASAN_SHELL_TESTS := tests/solver/test_dem_cli.sh tests/solver/test_regress.sh tests/solver/test_dem_diskfull.sh \
                    tests/solver/test_ckpt_corrupt.sh tests/solver/test_h5xdmf_paraview.sh \
                    tests/orch/test_sweep_basic.sh tests/orch/test_sweep_widen.sh tests/orch/test_readme_queries.sh
test-asan:
	ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	    $(MAKE) test-unit SANITIZE=address,undefined BUILD=$(ASAN_BUILD) UNIT_SHELL_TESTS="$(ASAN_SHELL_TESTS)"

bench: all
	@bash bench/run.sh $(BUILD)

# Fuzzing (libFuzzer, clang): every target for FUZZ_SECONDS (default 600) each; fuzz/run.sh builds them.
fuzz:
	DEM=$(BUILD)/dem bash fuzz/run.sh

format:
	clang-format -i solver/*.[ch] orchestrator/*.[ch] tests/*/*.[ch]

clean:
	rm -rf $(BUILD)

# The schema SQL is embedded with .incbin, which -MMD does not see.
$(BUILD)/orch/schema_sql.o $(BUILD)/orch/aggregate.o: $(wildcard schema/*.sql)

-include $(wildcard $(BUILD)/*/*.d)
