# afm — affordance maps for robots.
#
#   make            build the library, tools and tests into build/
#   make test       install missing Debian packages, build, run every test
#   make bench      run the benchmarks; results in build/bench/results.jsonl
#   make demo       run the main job on bundled data
#   make deps       install missing Debian packages (or print the command)
#   make model      train the models (synthetic rooms, then real scans too)
#   make labels-real  label the real ScanNet scans (../shared/data/scannet-rooms)
#   make eval-real  leave-one-room-out F1 on them (trains; about an hour)
#   make install PREFIX=/usr/local
#   make fuzz FUZZ_SECONDS=30    run the libFuzzer harnesses (clang)
#   make soak SOAK_MINUTES=30    afmd under load for that long (not in make test)
#   make faults FAULT_KILLS=100  afmd killed, on a full disk, with a corrupt
#                   snapshot (make test runs it with 5 kills)
#   SAN=1           build with AddressSanitizer + UndefinedBehaviorSanitizer
#                   (into build/san/ so it never mixes with the normal build)
#   SAN=thread      build with ThreadSanitizer into build/tsan/ (the daemon's
#                   threads; how to run it: daemon/README.md, Tests)
#
# A plain GNU Makefile: the project is one library and a handful of programs,
# and every dependency comes from Debian with pkg-config files (or, for
# OpenCV, whose split -dev packages ship none, fixed paths).

SAN ?= 0
ifeq ($(SAN),1)
BUILD ?= build/san
SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
OPT := -O1 -g
else ifeq ($(SAN),thread)
BUILD ?= build/tsan
SANFLAGS := -fsanitize=thread -fno-omit-frame-pointer
OPT := -O1 -g
else
BUILD ?= build
SANFLAGS :=
OPT := -O2 -g
endif

PREFIX ?= /usr/local
CXX ?= g++
CC ?= gcc
FUZZ_SECONDS ?= 20
FUZZ_RUNS ?= -1
NPROC := $(shell nproc 2>/dev/null || echo 2)

PKGS := eigen3 octomap liblzf
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
# The peers the benchmarks compare against; never linked into afm itself.
BENCH_LIBS := $(shell pkg-config --libs dynamicEDT3D 2>/dev/null) -lbenchmark
OPENCV_CFLAGS := -I/usr/include/opencv4
OPENCV_LIBS := -lopencv_imgcodecs -lopencv_imgproc -lopencv_core

WARN := -Wall -Wextra -Werror
# No fused multiply-adds behind our back: generated rooms and sampled meshes
# must come out bit-identical on every machine.
#
# Include paths follow the layers of docs/architecture.md: everything sees
# the public C API (lib/include) and nothing more, unless named below. The
# library's own objects add its private headers and afm_support
# (PRIVATE_INC); so do the programs that test or measure the library's
# internals, as the library itself: the unit tests (tests/unit), the
# benchmarks of internal functions (BENCH_INTERNAL), fuzz_svmlight
# (tests/fuzz/fuzz.mk) and the experiments. afmd adds afm_support alone.
CXXFLAGS_ALL := -std=c++17 $(OPT) $(WARN) $(SANFLAGS) -ffp-contract=off -fPIC -pthread \
	-Ilib/include $(PKG_CFLAGS) $(OPENCV_CFLAGS) $(CXXFLAGS)
SUPPORT_INC := -Isupport/include
PRIVATE_INC := -Ilib/src $(SUPPORT_INC)
# libafm.so exports what AFM_API marks (afm/common.h) and nothing else:
# hidden by default, and lib/libafm.map for the standard library's
# templates (tests/cli/test_exports.sh checks it).
VISIBILITY := -fvisibility=hidden -fvisibility-inlines-hidden
CFLAGS_ALL := -std=c11 $(OPT) $(WARN) $(SANFLAGS) -fPIC -pthread -Ilib/include $(CFLAGS)
LDFLAGS_ALL := $(SANFLAGS) -pthread $(LDFLAGS)
# FCL by hand: its fcl.pc adds -std=c++11, which would override ours.
FCL_LIBS := -lfcl -lccd
LIBS_ALL := $(PKG_LIBS) $(FCL_LIBS) $(OPENCV_LIBS) -llinear -lm

# --- afm_support: internal C++ shared by the library and afmd --------------
# (support/README.md). Its objects go into libafm.{a,so} too, which use
# them; a program that includes afm_support/ links $(SUPPORT_A) itself,
# before $(LIB_A), so that it never leans on libafm's own (hidden) copies.
SUPPORT_SRCS := $(sort $(wildcard support/src/*.cpp))
SUPPORT_OBJS := $(SUPPORT_SRCS:%.cpp=$(BUILD)/obj/%.o)
SUPPORT_A := $(BUILD)/lib/libafm_support.a

# --- the library -----------------------------------------------------------
LIB_SRCS := $(shell find lib/src -name '*.cpp' | sort)
LIB_OBJS := $(LIB_SRCS:%.cpp=$(BUILD)/obj/%.o)
LIB_A := $(BUILD)/lib/libafm.a
LIB_SO := $(BUILD)/lib/libafm.so

# --- tools: tools/<name>/*.cpp becomes build/bin/<name> ----------------------
TOOL_DIRS := $(sort $(dir $(wildcard tools/*/main.cpp)))
TOOLS := $(patsubst tools/%/,$(BUILD)/bin/%,$(TOOL_DIRS))

# --- tests: one GoogleTest binary of unit tests -----------------------------
TEST_SRCS := $(sort $(wildcard tests/unit/*.cpp))
TEST_OBJS := $(TEST_SRCS:%.cpp=$(BUILD)/obj/%.o)
TEST_BIN := $(BUILD)/tests/afm-unit

# --- benchmarks: bench/bench_*.cpp, each its own program, sharing the other
# bench/*.cpp files (bench_main.cpp holds main() and the JSON reporter) ------
BENCH_SRCS := $(filter-out bench/bench_main.cpp,$(sort $(wildcard bench/bench_*.cpp)))
BENCH_BINS := $(BENCH_SRCS:bench/%.cpp=$(BUILD)/bench/%)
BENCH_COMMON := $(filter-out $(BENCH_SRCS),$(sort $(wildcard bench/*.cpp)))
BENCH_COMMON_OBJS := $(BENCH_COMMON:%.cpp=$(BUILD)/obj/%.o)
# The benchmarks of the library's internal functions (the F1 argmax, the
# S-SVM's parts, the scorer's engines), which include lib/src as unit tests
# do; the others measure the public API.
BENCH_INTERNAL := bench_learn bench_peer_set bench_map bench_score

# --- LCM messages and the programs that use them (needs TEST_BIN above) ---
include lcmtypes/lcmtypes.mk
# --- afmd, the daemon (needs the LCM types above) ---
include daemon/daemon.mk
include daemon/bench.mk
# --- the fuzz harnesses as seed-replay programs (needs the daemon above) ---
include tests/fuzz/fuzz.mk

.PHONY: all lib tools tests test bench demo deps install uninstall fuzz soak faults clean model experiments labels-real eval-real
# Keep every object: pattern-rule intermediates are otherwise deleted.
.SECONDARY:
.DEFAULT_GOAL := all

all: lib tools tests

lib: $(LIB_A) $(LIB_SO) $(SUPPORT_A)
tools: $(TOOLS)
tests: $(TEST_BIN)

$(BUILD)/obj/%.o: %.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS_ALL) -MMD -MP -c $< -o $@

$(LIB_OBJS): CXXFLAGS_ALL += $(PRIVATE_INC) $(VISIBILITY)
$(SUPPORT_OBJS): CXXFLAGS_ALL += $(SUPPORT_INC) $(VISIBILITY)
$(TEST_OBJS): CXXFLAGS_ALL += $(PRIVATE_INC)

$(SUPPORT_A): $(SUPPORT_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(LIB_A): $(LIB_OBJS) $(SUPPORT_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(LIB_SO): $(LIB_OBJS) $(SUPPORT_OBJS) lib/libafm.map
	@mkdir -p $(dir $@)
	$(CXX) -shared -Wl,-soname,libafm.so.0 -Wl,--version-script=lib/libafm.map $(LDFLAGS_ALL) -o $@ \
		$(LIB_OBJS) $(SUPPORT_OBJS) $(LIBS_ALL)

# Tools link the static library so that build/bin programs run in place.
define tool_rule
$(BUILD)/bin/$(1): $(patsubst %.cpp,$(BUILD)/obj/%.o,$(wildcard tools/$(1)/*.cpp)) $(LIB_A)
	@mkdir -p $$(dir $$@)
	$$(CXX) $$(LDFLAGS_ALL) -o $$@ $$(filter %.o,$$^) $$(LIB_A) $$(LIBS_ALL)
endef
$(foreach t,$(patsubst tools/%/,%,$(TOOL_DIRS)),$(eval $(call tool_rule,$(t))))

$(TEST_BIN): $(TEST_OBJS) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $(TEST_OBJS) $(LIB_A) $(LIBS_ALL) -lgtest -lgtest_main

$(BENCH_INTERNAL:%=$(BUILD)/obj/bench/%.o): CXXFLAGS_ALL += $(PRIVATE_INC)

$(BUILD)/bench/%: $(BUILD)/obj/bench/%.o $(BENCH_COMMON_OBJS) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $< $(BENCH_COMMON_OBJS) $(LIB_A) $(LIBS_ALL) $(BENCH_LIBS)

# Experiments (experiments/*.cpp, one program each): not installed, not
# tested; docs/results.md says which numbers each made. They study the
# library's internals, so they see lib/src.
EXPERIMENT_BINS := $(patsubst experiments/%.cpp,$(BUILD)/experiments/%,$(wildcard experiments/*.cpp))
$(EXPERIMENT_BINS:$(BUILD)/experiments/%=$(BUILD)/obj/experiments/%.o): CXXFLAGS_ALL += $(PRIVATE_INC)
experiments: $(EXPERIMENT_BINS)
$(BUILD)/experiments/%: $(BUILD)/obj/experiments/%.o $(LIB_A)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $< $(LIB_A) $(LIBS_ALL)

deps:
	@scripts/deps.sh

# make test: set-up, build, then every suite; the last line is "N passed, N failed".
test: deps
	@$(MAKE) --no-print-directory -j$(NPROC) all
	@BUILD=$(BUILD) SAN=$(SAN) tests/run

bench: deps
	@$(MAKE) --no-print-directory -j$(NPROC) lib tools $(BENCH_BINS)
	@BUILD=$(BUILD) scripts/peer-data.sh
	@BUILD=$(BUILD) bench/run $(BENCH_BINS)

fuzz: deps
	@BUILD=$(BUILD) FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_RUNS=$(FUZZ_RUNS) tests/fuzz/run

SOAK_MINUTES ?= 30
soak: deps
	@$(MAKE) --no-print-directory -j$(NPROC) all
	@BUILD=$(BUILD) SOAK_MINUTES=$(SOAK_MINUTES) scripts/soak.sh

FAULT_KILLS ?= 100
faults: deps
	@$(MAKE) --no-print-directory -j$(NPROC) all
	@AFM_BUILD=$(BUILD) FAULT_KILLS=$(FAULT_KILLS) bash tests/cli/test_afmd_faults.sh

demo: deps
	@$(MAKE) --no-print-directory -j$(NPROC) all
	@BUILD=$(BUILD) scripts/demo.sh

# make model: the models, trained reproducibly: data/models/synthetic.afm on
# the benchmark rooms, data/models/default.afm on those and the real scans.
model: deps
	@$(MAKE) --no-print-directory -j$(NPROC) lib tools
	@BUILD=$(BUILD) scripts/train-default-model.sh

# make labels-real: region labels of the real ScanNet scans (../shared/data).
labels-real: deps
	@$(MAKE) --no-print-directory -j$(NPROC) $(BUILD)/bin/afm-scan2cad $(BUILD)/bin/afm-label
	@BUILD=$(BUILD) scripts/label-real-rooms.sh

# make eval-real: the real-room benchmark (leave-one-room-out), not in make test.
eval-real: deps
	@$(MAKE) --no-print-directory -j$(NPROC) tools
	@BUILD=$(BUILD) scripts/eval-real.sh

install: lib tools
	install -d $(DESTDIR)$(PREFIX)/include/afm $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/bin
	install -m 644 lib/include/afm/*.h $(DESTDIR)$(PREFIX)/include/afm/
	install -m 644 $(LIB_A) $(DESTDIR)$(PREFIX)/lib/
	install -m 755 $(LIB_SO) $(DESTDIR)$(PREFIX)/lib/libafm.so.0
	ln -sf libafm.so.0 $(DESTDIR)$(PREFIX)/lib/libafm.so
	$(if $(TOOLS),install -m 755 $(TOOLS) $(DESTDIR)$(PREFIX)/bin/)
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(shell scripts/version.sh)|g' \
		lib/afm.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/afm.pc

uninstall:
	rm -rf $(DESTDIR)$(PREFIX)/include/afm
	rm -f $(DESTDIR)$(PREFIX)/lib/libafm.a $(DESTDIR)$(PREFIX)/lib/libafm.so $(DESTDIR)$(PREFIX)/lib/libafm.so.0
	rm -f $(DESTDIR)$(PREFIX)/lib/pkgconfig/afm.pc
	rm -f $(patsubst $(BUILD)/bin/%,$(DESTDIR)$(PREFIX)/bin/%,$(TOOLS))

clean:
	rm -rf build

-include $(shell find $(BUILD)/obj -name '*.d' 2>/dev/null)
