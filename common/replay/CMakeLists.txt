# The DDS-free part of kite-replay (docs/replay.md): kite_sample_header (the serialized
# sample header, also used by kite_replay_io) and kite_replay_core (the replay window and
# schedule, the replay engine over a Port, and the --compare engine).
kite_library(NAME kite_sample_header SOURCES sample_header.cpp)
if(TARGET kite_mcap)
  kite_library(NAME kite_replay_core SOURCES schedule.cpp compare.cpp engine.cpp
               DEPS kite_mcap kite_sample_header kite_stats)
  kite_test(NAME replay_core_test SOURCES test/replay_core_test.cpp DEPS kite_replay_core
            LABELS unit)
  kite_test(NAME replay_engine_test SOURCES test/replay_engine_test.cpp DEPS kite_replay_core
            LABELS unit)
endif()
