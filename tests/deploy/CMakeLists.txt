# Deployment: the Debian packages (cpack into a temporary folder, read with dpkg-deb; nothing is
# installed) and the 5g profile through a Fast DDS discovery server on loopback.
add_test(NAME deploy.packages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packages.sh ${PROJECT_BINARY_DIR})
# cpack takes ~30 s on an idle machine (dpkg-shlibdeps, compression), more beside an emulation.
set_tests_properties(deploy.packages PROPERTIES LABELS deploy TIMEOUT 300)
add_test(NAME deploy.discovery_server COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/discovery.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(deploy.discovery_server PROPERTIES LABELS deploy TIMEOUT 120)
