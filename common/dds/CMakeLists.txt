# kite_dds: the DDS layer of the service shells (never linked by a core library).
kite_library(NAME kite_dds
  SOURCES settings.cpp participant.cpp topics.cpp stamp.cpp data_waiter.cpp socket_check.cpp
          realtime.cpp
  DEPS kite_msgs fastrtps fastcdr Threads::Threads)

kite_test(NAME dds_unit_test
  SOURCES test/qos_check_test.cpp test/latest_box_test.cpp test/settings_test.cpp
  DEPS kite_dds LABELS unit TIMEOUT 60)
