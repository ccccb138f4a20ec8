# raylab build.
#
#   make              library (build/libraylab.a) and CLI (build/raylab)
#   make test         deps, then every cmocka test in tests/
#   make test SANITIZE=1   the same under ASan + UBSan (build-san/)
#   make fuzz         libFuzzer harnesses (clang, build-fuzz/), FUZZ_SECONDS each
#   make validate     deps, then the main job over scenes/
#   make validate SHARD=i/N   the i-th of N shares of the scenes (a job array);
#                     make validate-merge SHARDS="report-shard-1-of-N ..." joins them;
#                     make validate-shards checks 2 merged shards = one run
#   make bench        benchmarks (not part of test), then make stress
#   make stress       the stress families at full size (STRESS_SIZE=1000;
#                     make test runs them at 20)
#   make mutate       seeded faults, each must be caught (tests/mutate/)
#   make docs         POV-Ray gallery in docs/gallery/
#   make install PREFIX=/usr/local DESTDIR=
#
# Sources are found by wildcard: a new module is a new file (or a new folder
# solver/MODULE/), not a Makefile edit.  solver/ is the library proper, one
# folder per module (docs/architecture.md); its public headers rl_*.h are
# installed side by side in one include directory.  povgen/ and compare/ are
# tool modules linked into the CLI and the tests.

CC      ?= cc
PREFIX  ?= /usr/local
DESTDIR ?=
VERSION := 0.1.0

ifeq ($(FUZZ),1)
# libFuzzer: every object instrumented for coverage, ASan and UBSan; only the
# harnesses link the fuzzer's main (tests/fuzz/).
CC      := clang
BUILD   ?= build-fuzz
OPT     := -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
LDSAN   := -fsanitize=address,undefined
else ifeq ($(SANITIZE),1)
BUILD   ?= build-san
OPT     := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined
LDSAN   := -fsanitize=address,undefined
else
BUILD   ?= build
# -O3, and link-time optimization for the raylab binary alone: the hot
# paths cross files (trace -> surface -> structure -> root solve ->
# expression), and inlining across them took 7 % off Example 1.8's render
# (docs/benchmarks.md).  The objects are fat, so the tests and benchmarks
# link their ordinary code without a link-time pass of their own (one each
# made the test build nine times slower); their own code stays at -O2,
# where GCC 12's -O3 warns of uninitialized values and dangling pointers
# that are not there.
OPT     := -O3 -g -flto=auto -ffat-lto-objects
LTO_LINK := -flto=auto -O3 -g -Wall -Wextra -Werror
TEST_OPT := -O2 -g
LDSAN   :=
endif
LTO_LINK ?=
TEST_OPT ?= $(OPT)
$(BUILD)/tests/%.o $(BUILD)/bench/%.o: OPT := $(TEST_OPT)
NO_LTO  := $(if $(LTO_LINK),-fno-lto)

PNG_CFLAGS := $(shell pkg-config --cflags libpng 2>/dev/null)
PNG_LIBS   := $(shell pkg-config --libs libpng 2>/dev/null || echo -lpng)
CMOCKA_LIBS := $(shell pkg-config --libs cmocka 2>/dev/null || echo -lcmocka)
# Benchmarks compare against libmuparser (the library a user would pick) when present.
BENCH_CFLAGS := $(shell pkg-config --exists muparser 2>/dev/null && echo -DHAVE_MUPARSER $$(pkg-config --cflags muparser))
BENCH_LIBS   := $(shell pkg-config --libs muparser 2>/dev/null)

SOLVER_DIRS := $(sort $(patsubst %/,%,$(dir $(wildcard solver/*/rl_*.h))))
SOLVER_PUB  := $(wildcard solver/*/rl_*.h)

CFLAGS  ?=
CFLAGS  += -std=c11 -D_POSIX_C_SOURCE=200809L $(OPT) -Wall -Wextra -Werror \
           $(addprefix -I,$(SOLVER_DIRS)) -Ipovgen -Icompare $(PNG_CFLAGS) -fopenmp
# OpenMP: raylab render runs over pixel tiles (solver/render/), in every build
LDLIBS  := $(PNG_LIBS) -lm -fopenmp

SOLVER_SRC := $(wildcard solver/*/*.c)
TOOLS_SRC  := $(wildcard povgen/*.c compare/*.c)
CLI_SRC    := $(wildcard cli/*.c)
TEST_SRC   := $(wildcard tests/test_*.c)
TEST_UTIL  := $(wildcard tests/util_*.c)
BENCH_SRC  := $(wildcard bench/bench_*.c)

SOLVER_OBJ := $(SOLVER_SRC:%.c=$(BUILD)/%.o)
TOOLS_OBJ  := $(TOOLS_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ    := $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_UTIL_OBJ := $(TEST_UTIL:%.c=$(BUILD)/%.o)
TEST_BIN   := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
BENCH_BIN  := $(BENCH_SRC:bench/%.c=$(BUILD)/bench/%)
# validate's own tools (tests/tool_*.c): the doctor of compare's self-test
TOOL_BIN   := $(patsubst tests/%.c,$(BUILD)/tests/%,$(wildcard tests/tool_*.c))
FUZZ_SRC   := $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_BIN   := $(patsubst tests/fuzz/fuzz_%.c,$(BUILD)/fuzz/fuzz_%,$(filter-out tests/fuzz/fuzz_targets.c,$(FUZZ_SRC)))
FUZZ_TARGETS_OBJ := $(BUILD)/tests/fuzz/fuzz_targets.o
FUZZ_SECONDS ?= 20

LIB   := $(BUILD)/libraylab.a
TLIB  := $(BUILD)/libraylab_tools.a
RAYLAB := $(BUILD)/raylab

.PHONY: all test validate validate-merge validate-shards bench stress docs deps install clean baseline mutate mutate-shards fuzz fuzz-bins
all: $(RAYLAB) $(LIB)

# The Makefile is a prerequisite: a change of flags rebuilds every object
# (else a build directory mixes objects of two settings).
$(BUILD)/%.o: %.c Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

$(LIB): $(SOLVER_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(TLIB): $(TOOLS_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $(TOOLS_OBJ)

$(RAYLAB): $(CLI_OBJ) $(TLIB) $(LIB)
	$(CC) $(LDSAN) $(LTO_LINK) -o $@ $(CLI_OBJ) $(TLIB) $(LIB) $(LDLIBS)

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(TEST_UTIL_OBJ) $(TLIB) $(LIB)
	$(CC) $(LDSAN) $(NO_LTO) -o $@ $< $(TEST_UTIL_OBJ) $(TLIB) $(LIB) $(CMOCKA_LIBS) $(LDLIBS)

$(BUILD)/tests/tool_%: $(BUILD)/tests/tool_%.o $(TLIB) $(LIB)
	$(CC) $(LDSAN) $(NO_LTO) -o $@ $< $(TLIB) $(LIB) $(LDLIBS)

# The corpus replay feeds tests/fuzz/corpus/ to the fuzzers' entry points.
$(BUILD)/tests/test_fuzz_replay: $(BUILD)/tests/test_fuzz_replay.o $(FUZZ_TARGETS_OBJ) $(TLIB) $(LIB)
	$(CC) $(LDSAN) $(NO_LTO) -o $@ $< $(FUZZ_TARGETS_OBJ) $(TLIB) $(LIB) $(LDLIBS)

$(BUILD)/fuzz/fuzz_%: $(BUILD)/tests/fuzz/fuzz_%.o $(FUZZ_TARGETS_OBJ) $(TLIB) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) -fsanitize=fuzzer,address,undefined -o $@ $< $(FUZZ_TARGETS_OBJ) $(TLIB) $(LIB) $(LDLIBS)

$(BUILD)/bench/%.o: bench/%.c Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(BENCH_CFLAGS) -MMD -MP -c $< -o $@

$(BUILD)/bench/%: $(BUILD)/bench/%.o $(TLIB) $(LIB)
	$(CC) $(LDSAN) $(NO_LTO) -o $@ $< $(TLIB) $(LIB) $(LDLIBS) $(BENCH_LIBS)

deps:
	@sh .ci/deps.sh

# Each test binary runs from the repository root so that it finds scenes/.
test: deps
	@$(MAKE) --no-print-directory $(RAYLAB) $(TEST_BIN)
	@RAYLAB=$(RAYLAB) sh tests/run.sh $(TEST_BIN)

validate: deps $(RAYLAB) $(TOOL_BIN)
	@RAYLAB=$(RAYLAB) DOCTOR=$(BUILD)/tests/tool_doctor SHARD=$(SHARD) sh tests/validate.sh

# Join the reports of `make validate SHARD=i/N` runs into report/.
validate-merge: $(RAYLAB)
	@RAYLAB=$(RAYLAB) sh tests/validate-merge.sh $(SHARDS)

# Two shards merged must give the unsharded report (tests/validate-shards.sh).
validate-shards: deps $(RAYLAB)
	@RAYLAB=$(RAYLAB) sh tests/validate-shards.sh

# Keep the last validation's results as the baseline the report compares with.
baseline:
	@sh tests/validate.sh --baseline

# The mutation self-test (tests/mutate/): not part of CI, it takes about an
# hour.  MUTATE_ARGS="--only M01,M02" runs a few.
mutate: deps
	@sh .ci/deps.sh mutate
	@python3 tests/mutate/mutate.py --report mutate-report.md $(MUTATE_ARGS)

# The same in two halves at once (one per core), joined into mutate-report.md.
mutate-shards: deps
	@sh .ci/deps.sh mutate
	@python3 tests/mutate/mutate.py --shard 1/2 --report mutate-report-1.md $(MUTATE_ARGS) > mutate-1.log 2>&1 & \
	 python3 tests/mutate/mutate.py --shard 2/2 --report mutate-report-2.md $(MUTATE_ARGS) > mutate-2.log 2>&1; \
	 wait; cat mutate-1.log mutate-2.log; \
	 python3 tests/mutate/mutate.py --merge mutate-report-1.md.json mutate-report-2.md.json --report mutate-report.md

# Each harness for FUZZ_SECONDS, one after the other (one core), from the corpus.
fuzz:
	@sh .ci/deps.sh fuzz
	@$(MAKE) --no-print-directory FUZZ=1 fuzz-bins
	@FUZZ_SECONDS=$(FUZZ_SECONDS) sh tests/fuzz/run.sh build-fuzz/fuzz

fuzz-bins: $(FUZZ_BIN)

# keep the harness objects between runs (make would delete them as intermediates)
.SECONDARY: $(patsubst $(BUILD)/fuzz/%,$(BUILD)/tests/fuzz/%.o,$(FUZZ_BIN))

bench:
	@sh .ci/deps.sh bench
	@$(MAKE) --no-print-directory $(RAYLAB) $(BENCH_BIN)
	@RAYLAB=$(RAYLAB) BUILD=$(BUILD) sh bench/run.sh
	@$(MAKE) --no-print-directory stress

STRESS_SIZE ?= 1000
stress: $(BUILD)/tests/test_stress
	@STRESS_SIZE=$(STRESS_SIZE) $(BUILD)/tests/test_stress

docs: deps $(RAYLAB)
	@RAYLAB=$(RAYLAB) sh docs/make-gallery.sh

install: $(RAYLAB) $(LIB)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib \
	  $(DESTDIR)$(PREFIX)/include/raylab $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 755 $(RAYLAB) $(DESTDIR)$(PREFIX)/bin/raylab
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/libraylab.a
	install -m 644 $(SOLVER_PUB) $(DESTDIR)$(PREFIX)/include/raylab/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(VERSION)|g' \
	  solver/raylab.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/raylab.pc

clean:
	rm -rf build build-san build-fuzz

-include $(SOLVER_OBJ:.o=.d) $(TOOLS_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TEST_BIN:=.d) $(TOOL_BIN:=.d) $(FUZZ_TARGETS_OBJ:.o=.d)
