# daemon/bench.mk — bench/bench_afmd (afmd's latencies), included by the top
# Makefile after daemon.mk: the top bench rule builds it like every
# bench/bench_*.cpp; here are the daemon's flags and libraries it needs.
$(BUILD)/obj/bench/bench_afmd.o: CXXFLAGS_ALL += $(LCMTYPES_CFLAGS) -Idaemon -Ibench/lcm
$(BUILD)/obj/bench/bench_afmd.o: | $(LCMTYPES_HDRS)
$(BUILD)/bench/bench_afmd: $(AFMD_LIB) $(SUPPORT_A) $(LCM_ECHO_OBJS) $(BUILD)/obj/bench/lcm/netns.o $(LCMTYPES_LIB)
$(BUILD)/bench/bench_afmd: BENCH_LIBS += $(LCM_ECHO_OBJS) $(BUILD)/obj/bench/lcm/netns.o $(AFMD_LIB) $(SUPPORT_A) $(LIB_A) \
	$(LCMTYPES_LIBS) $(DDS_LIBS) $(LIBS_ALL)
