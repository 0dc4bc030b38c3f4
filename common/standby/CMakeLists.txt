# Hot standbys and changes of owner (issue 14, docs/services.md "Standby and swap"): the
# comparison of a standby's would-be outputs with the owner's (SyncMonitor, the in-sync rule
# per service) and the detection of a change of owner on a topic (OwnerChangeTracker). Pure:
# no DDS, no clock (times are passed in).
kite_library(NAME kite_standby SOURCES sync_monitor.cpp owner_change.cpp)
kite_test(NAME standby_test SOURCES test/sync_monitor_test.cpp test/owner_change_test.cpp
          DEPS kite_standby LABELS unit)
