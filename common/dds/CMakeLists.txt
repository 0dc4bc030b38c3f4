# kite_dds_settings: the plain DdsSettings struct and its validation (no Fast DDS), so that
# the typed system config (common/config, section `dds`) can bind and validate it.
# security.cpp: the keystore checks (OpenSSL's libcrypto, Debian libssl-dev), so that the
# service runner can refuse a bad keystore with exit 2 before any DDS entity.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
kite_library(NAME kite_dds_settings SOURCES settings.cpp security.cpp DEPS OpenSSL::Crypto)

# kite_dds: the DDS layer of the service shells (never linked by a core library).
kite_library(NAME kite_dds
  SOURCES participant.cpp discovery_watch.cpp topics.cpp stamp.cpp data_waiter.cpp socket_check.cpp realtime.cpp
  DEPS kite_dds_settings kite_msgs fastrtps fastcdr Threads::Threads)

kite_test(NAME dds_unit_test
  SOURCES test/qos_check_test.cpp test/latest_box_test.cpp test/settings_test.cpp
          test/discovery_watch_test.cpp
  DEPS kite_dds LABELS unit TIMEOUT 60)
