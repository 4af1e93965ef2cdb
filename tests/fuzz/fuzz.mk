# tests/fuzz/fuzz.mk — the fuzz harnesses as replay programs, included by the
# top Makefile after daemon/daemon.mk.
#
# Every tests/fuzz/fuzz_NAME.cpp is linked with tests/fuzz/replay_main.cpp
# into $(BUILD)/tests/fuzz/replay_NAME, built by the normal compiler with the
# build's flags (and sanitizers under SAN=1). tests/cli/test_fuzz_seeds.sh
# runs each over tests/fuzz/seeds/NAME/ without mutation, so every crash a
# fuzzer ever found, kept there as a seed, fails `make test` if it comes
# back. `make fuzz` (tests/fuzz/run) builds the same harnesses with clang's
# libFuzzer and mutates them.
#
# Harnesses named fuzz_afmd_*.cpp drive the daemon's handlers and link its
# parts as afmd-unit does.

FUZZ_HARNESS_SRCS := $(sort $(wildcard tests/fuzz/fuzz_*.cpp))
FUZZ_NAMES := $(FUZZ_HARNESS_SRCS:tests/fuzz/fuzz_%.cpp=%)
FUZZ_REPLAY_BINS := $(FUZZ_NAMES:%=$(BUILD)/tests/fuzz/replay_%)
FUZZ_REPLAY_MAIN := $(BUILD)/obj/tests/fuzz/replay_main.o
FUZZ_AFMD_OBJS := $(patsubst %.cpp,$(BUILD)/obj/%.o,$(filter tests/fuzz/fuzz_afmd_%,$(FUZZ_HARNESS_SRCS)))
tests: $(FUZZ_REPLAY_BINS)

# fuzz_svmlight fuzzes the SVM-light parser on buffers and the S-SVM's
# history, which are internal (learn/feature_matrix.h, ssvm_matrix.h), so
# it sees lib/src as unit tests do; the others need the public API alone.
$(BUILD)/obj/tests/fuzz/fuzz_svmlight.o: CXXFLAGS_ALL += $(PRIVATE_INC)

$(FUZZ_AFMD_OBJS): CXXFLAGS_ALL += $(LCMTYPES_CFLAGS) -Idaemon -I$(DDS_GEN_DIR)
$(FUZZ_AFMD_OBJS): | $(LCMTYPES_HDRS) $(DDS_GEN_HDR)

$(BUILD)/tests/fuzz/replay_afmd_%: $(BUILD)/obj/tests/fuzz/fuzz_afmd_%.o $(FUZZ_REPLAY_MAIN) $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) \
		$(LCMTYPES_LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $< $(FUZZ_REPLAY_MAIN) $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIBS) $(LIBS_ALL) $(DDS_LIBS)

$(BUILD)/tests/fuzz/replay_%: $(BUILD)/obj/tests/fuzz/fuzz_%.o $(FUZZ_REPLAY_MAIN) $(LIB_A)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $< $(FUZZ_REPLAY_MAIN) $(LIB_A) $(LIBS_ALL)
