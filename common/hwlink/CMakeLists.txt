kite_library(NAME kite_hwlink SOURCES frame.cpp DEPS ZLIB::ZLIB)
kite_test(NAME hwlink_test SOURCES test/frame_test.cpp DEPS kite_hwlink)
