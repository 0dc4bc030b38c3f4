# kite_viewer: the pure side of kite-viewer (services/viewer): its settings, the Foxglove
# WebSocket protocol messages, the bounded per-client send queue, the asset path rule.
kite_library(NAME kite_viewer_settings SOURCES viewer_settings.cpp)
kite_library(NAME kite_viewer SOURCES foxglove.cpp client_queue.cpp asset_path.cpp
             DEPS kite_viewer_settings nlohmann_json::nlohmann_json)
kite_test(NAME viewer_test SOURCES test/viewer_test.cpp DEPS kite_viewer LABELS unit TIMEOUT 60)
