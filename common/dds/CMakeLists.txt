# kite_dds_settings: the plain DdsSettings struct and its validation (no Fast DDS), so that
# the typed system config (common/config, section `dds`) can bind and validate it.
kite_library(NAME kite_dds_settings SOURCES settings.cpp)

# kite_dds: the DDS layer of the service shells (never linked by a core library).
kite_library(NAME kite_dds
  SOURCES participant.cpp topics.cpp stamp.cpp data_waiter.cpp socket_check.cpp realtime.cpp
  DEPS kite_dds_settings kite_msgs fastrtps fastcdr Threads::Threads)

kite_test(NAME dds_unit_test
  SOURCES test/qos_check_test.cpp test/latest_box_test.cpp test/settings_test.cpp
  DEPS kite_dds LABELS unit TIMEOUT 60)
