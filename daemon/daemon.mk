# daemon/daemon.mk — afmd, included by the top Makefile after lcmtypes.mk.
#
# daemon/*.cpp except main.cpp are the daemon's parts; they go into
# $(BUILD)/lib/libafmd.a so that tests (tests/daemon/) link them without
# main. $(BUILD)/bin/afmd is main.cpp plus those parts. They see the
# public API and afm_support, never lib/src; whatever links them links
# $(SUPPORT_A) too.

AFMD_SRCS := $(filter-out daemon/main.cpp,$(sort $(wildcard daemon/*.cpp)))
AFMD_OBJS := $(AFMD_SRCS:%.cpp=$(BUILD)/obj/%.o)
AFMD_LIB := $(BUILD)/lib/libafmd.a
AFMD_BIN := $(BUILD)/bin/afmd
AFMD_TEST_SRCS := $(sort $(wildcard tests/daemon/*.cpp))
AFMD_TEST_OBJS := $(AFMD_TEST_SRCS:%.cpp=$(BUILD)/obj/%.o)
AFMD_TEST_BIN := $(BUILD)/tests/afmd-unit
# Cyclone DDS for the ROS 2 grids (dds.cpp).
DDS_LIBS := -lddsc

$(AFMD_OBJS) $(BUILD)/obj/daemon/main.o $(AFMD_TEST_OBJS): CXXFLAGS_ALL += $(LCMTYPES_CFLAGS) -Idaemon
# afmd's parts use afm_support (support/README.md) besides the public API.
$(AFMD_OBJS): CXXFLAGS_ALL += $(SUPPORT_INC)
$(AFMD_OBJS) $(BUILD)/obj/daemon/main.o $(AFMD_TEST_OBJS): | $(LCMTYPES_HDRS)

$(AFMD_LIB): $(AFMD_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(AFMD_BIN): $(BUILD)/obj/daemon/main.o $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $< $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIBS) $(LIBS_ALL) $(DDS_LIBS)

$(AFMD_TEST_BIN): $(AFMD_TEST_OBJS) $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $(AFMD_TEST_OBJS) $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIBS) $(LIBS_ALL) $(DDS_LIBS) \
		-lgtest -lgtest_main

# Experiments on afmd's World (experiments/afmd_*.cpp, see the Makefile's
# experiments): linked with the daemon's parts.
AFMD_EXPERIMENTS := $(patsubst experiments/%.cpp,$(BUILD)/experiments/%,$(wildcard experiments/afmd_*.cpp))
AFMD_EXPERIMENT_OBJS := $(AFMD_EXPERIMENTS:$(BUILD)/experiments/%=$(BUILD)/obj/experiments/%.o)
$(AFMD_EXPERIMENT_OBJS): CXXFLAGS_ALL += $(LCMTYPES_CFLAGS) -Idaemon
$(AFMD_EXPERIMENT_OBJS): | $(LCMTYPES_HDRS)
$(AFMD_EXPERIMENTS): $(BUILD)/experiments/%: $(BUILD)/obj/experiments/%.o $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $< $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIBS) $(LIBS_ALL) $(DDS_LIBS)

.PHONY: afmd
afmd: $(AFMD_BIN)
all: $(AFMD_BIN)
tests: $(AFMD_TEST_BIN)

# afmctl: talks to afmd, makes scan logs (daemon/afmctl/).
AFMCTL_SRCS := $(sort $(wildcard daemon/afmctl/*.cpp))
AFMCTL_OBJS := $(AFMCTL_SRCS:%.cpp=$(BUILD)/obj/%.o)
AFMCTL_BIN := $(BUILD)/bin/afmctl
$(AFMCTL_OBJS): CXXFLAGS_ALL += $(LCMTYPES_CFLAGS) -Idaemon
$(AFMCTL_OBJS): | $(LCMTYPES_HDRS)
$(AFMCTL_BIN): $(AFMCTL_OBJS) $(LIB_A) $(LCMTYPES_LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $(AFMCTL_OBJS) $(LIB_A) $(LCMTYPES_LIBS) $(LIBS_ALL)
all: $(AFMCTL_BIN)

# --- the grids for ROS 2 (dds.cpp, daemon/ros2/README.md) -------------------
# idlc makes C from daemon/ros2/occupancy_grid.idl into $(BUILD)/ros2/
# (occupancy_grid.{c,h}); its object goes into libafmd.a, and dds.o and the
# test programs compile after the header exists (then their .d files track
# it). -x final pins the extensibility rosidl's IDL implies (plain CDR).
IDLC ?= idlc
DDS_IDL := daemon/ros2/occupancy_grid.idl
DDS_GEN_DIR := $(BUILD)/ros2
DDS_GEN_SRC := $(DDS_GEN_DIR)/occupancy_grid.c
DDS_GEN_HDR := $(DDS_GEN_DIR)/occupancy_grid.h
DDS_GEN_OBJ := $(BUILD)/obj/ros2/occupancy_grid.o

$(DDS_GEN_SRC) $(DDS_GEN_HDR) &: $(DDS_IDL) daemon/daemon.mk
	@mkdir -p $(DDS_GEN_DIR)
	$(IDLC) -x final -t -o $(DDS_GEN_DIR) $(DDS_IDL)

$(DDS_GEN_OBJ): $(DDS_GEN_SRC) $(DDS_GEN_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -I$(DDS_GEN_DIR) -MMD -MP -c $< -o $@

$(BUILD)/obj/daemon/dds.o: CXXFLAGS_ALL += -I$(DDS_GEN_DIR)
$(BUILD)/obj/daemon/dds.o: | $(DDS_GEN_HDR)
$(AFMD_LIB): $(DDS_GEN_OBJ)

# Test programs (tests/cli/test_afmd_dds.sh): afm-dds-writer publishes known
# grids with DdsPublisher; afm-dds-reader subscribes as a ROS 2 node would
# and checks the bytes against ROS 2's layout. In tests/daemon/dds/, not
# tests/daemon/, because each has its own main.
DDS_READER_OBJ := $(BUILD)/obj/tests/daemon/dds/afm_dds_reader.o
DDS_WRITER_OBJ := $(BUILD)/obj/tests/daemon/dds/afm_dds_writer.o
DDS_TEST_BINS := $(BUILD)/tests/afm-dds-reader $(BUILD)/tests/afm-dds-writer
$(DDS_READER_OBJ) $(DDS_WRITER_OBJ): CXXFLAGS_ALL += $(LCMTYPES_CFLAGS) -Idaemon -I$(DDS_GEN_DIR)
$(DDS_READER_OBJ) $(DDS_WRITER_OBJ): | $(LCMTYPES_HDRS) $(DDS_GEN_HDR)
tests: $(DDS_TEST_BINS)

$(BUILD)/tests/afm-dds-reader: $(DDS_READER_OBJ) $(DDS_GEN_OBJ)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $^ $(DDS_LIBS)

$(BUILD)/tests/afm-dds-writer: $(DDS_WRITER_OBJ) $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIB)
	@mkdir -p $(dir $@)
	$(CXX) $(LDFLAGS_ALL) -o $@ $< $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) $(LCMTYPES_LIBS) $(LIBS_ALL) $(DDS_LIBS)
