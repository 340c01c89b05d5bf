# Deployment: the Debian packages (cpack into a temporary folder, read with dpkg-deb; nothing is
# installed) and the 5g profile through a Fast DDS discovery server on loopback.
add_test(NAME deploy.packages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/packages.sh ${PROJECT_BINARY_DIR})
# cpack takes ~30 s on an idle machine (dpkg-shlibdeps, compression), more beside an emulation.
# Its compression takes both cores, so it does not run beside the multi-process tests (lock
# dds_shm): there a drone host starved for 1 s is taken as gone (dg-paas), which failed a
# scripted-fault mission once side by side.
set_tests_properties(deploy.packages PROPERTIES LABELS deploy TIMEOUT 300 RESOURCE_LOCK dds_shm)
add_test(NAME deploy.discovery_server COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/discovery.sh ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(deploy.discovery_server PROPERTIES LABELS deploy TIMEOUT 120)
