# install() rules: `cmake --install build --prefix /opt/kite` lays out what the systemd
# units of deploy/systemd and docs/deployment.md expect:
#   bin/kite-*        every executable of services/ and tools/ whose name starts with kite-
#                     (the services of kite@%i.service, the tools); test and bench
#                     programs stay in the build tree
#   deploy/           the units, kite-wait-addresses, the discovery-server wrapper, the DDS
#                     profile (deploy/dds/kite_loopback.xml), the keystore tool
#                     (deploy/security/kite-keystore), the host maps and render.py
#   config/           default.yaml (-> /etc/kite/default.yaml) and the scenarios
#   docs/             the documentation the units point at (Documentation=)
#   share/kite_guidance/viewer/www   the viewer's page (services/viewer/CMakeLists.txt)
# tests/install checks it: it installs into a scratch prefix and looks for every path of
# every unit's ExecStart/ExecStartPre.
function(kite_install_executables dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  if(NOT dir MATCHES "^${CMAKE_SOURCE_DIR}/(services|tools)/")
    set(targets)
  endif()
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE" AND t MATCHES "^kite-")
      install(TARGETS ${t} RUNTIME DESTINATION bin)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d ${subdirs})
    kite_install_executables(${d})
  endforeach()
endfunction()
kite_install_executables(${CMAKE_SOURCE_DIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/deploy/ DESTINATION deploy USE_SOURCE_PERMISSIONS
        PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/config/ DESTINATION config)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION docs)
