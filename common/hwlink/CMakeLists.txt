# The hardware link (docs/hardware-link.md): frame codec, validator and stream synchroniser,
# settings, fault injector. Only zlib: the link's untrusted-input code stays small.
kite_library(NAME kite_hwlink SOURCES frame.cpp validator.cpp link_settings.cpp fault_injector.cpp
             DEPS ZLIB::ZLIB)
# The conversions at both ends (sim sample -> frame -> cascade measurement).
kite_library(NAME kite_hwlink_convert SOURCES convert.cpp DEPS kite_hwlink kite_sim kite_cascade)
kite_test(NAME hwlink_test
          SOURCES test/frame_test.cpp test/stream_sync_test.cpp test/fault_injector_test.cpp
                  test/convert_test.cpp
          DEPS kite_hwlink kite_hwlink_convert)
