# kite-topics: the topic table as text or JSON (input of deploy/security/kite-keystore).
add_executable(kite-topics main.cpp)
target_link_libraries(kite-topics PRIVATE kite_dds nlohmann_json::nlohmann_json kite_warnings)
