# Install rules and the Debian packages (`cpack -G DEB` in the build folder; docs/deploy.md).
# Four packages, by who runs what on a real deployment:
#   deformguide-common  QoS profiles, /etc/deformguide/deformguide.env, the service user, dg-ctl: what
#                       every host needs (and dg-ctl to check a host is on the swarm's DDS domain)
#   deformguide-agent   dg-agent + dg-agent@.service, and dg-px4 + dg-px4@.service (its PX4 bridge): every drone
#   deformguide-ground  dg-mapper, dg-paas, dg-guidance, dg-record, dg-report, dg-viz, dg-ros2, their
#                       units and the discovery server's: the ground station (or the one drone that hosts DG)
#   deformguide-tools   emulation, measurement and benchmarks: dg-launch, dg-sim, dg-run, dg-bench,
#                       dg-latency, dg-netem, dg-netns, dg-paas-solve, dg-keys: a development machine
# The paths the programs search are fixed: QoS in /usr/share/deformguide/qos (common/dds/node.cpp),
# dg-report's viewer in ../share/deformguide beside the executable, dg-netns in
# /usr/share/deformguide/netem, so the packages install under /usr.
include(GNUInstallDirs)
set(dg_share ${CMAKE_INSTALL_DATADIR}/deformguide)
set(dg_units lib/systemd/system)

install(TARGETS dg-ctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT common)
install(DIRECTORY deploy/qos/ DESTINATION ${dg_share}/qos COMPONENT common FILES_MATCHING PATTERN "*.xml")
install(FILES deploy/systemd/deformguide.env DESTINATION /etc/deformguide COMPONENT common)
install(FILES deploy/systemd/deformguide.sysusers DESTINATION lib/sysusers.d RENAME deformguide.conf
  COMPONENT common)
install(FILES docs/deploy.md docs/cli.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/deformguide-common COMPONENT common)

install(TARGETS dg-agent dg-px4 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT agent)
install(FILES deploy/systemd/dg-agent@.service deploy/systemd/dg-px4@.service DESTINATION ${dg_units} COMPONENT agent)

install(TARGETS dg-mapper dg-paas dg-guidance dg-record dg-report dg-viz dg-ros2
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ground)
install(FILES deploy/systemd/dg-mapper.service deploy/systemd/dg-paas.service deploy/systemd/dg-guidance.service
  deploy/systemd/dg-record.service deploy/systemd/dg-discovery.service DESTINATION ${dg_units} COMPONENT ground)
install(FILES ${PROJECT_BINARY_DIR}/share/deformguide/report.js DESTINATION ${dg_share} COMPONENT ground)
install(DIRECTORY ${PROJECT_BINARY_DIR}/share/deformguide/foxglove DESTINATION ${dg_share} COMPONENT ground)
# Shapes for dg-paas --shape / dg-ctl shape, scenarios for dg-ctl start / dg-mapper --scenario.
install(DIRECTORY deploy/shapes deploy/scenarios DESTINATION ${dg_share} COMPONENT ground)

install(TARGETS dg-launch dg-sim dg-run dg-bench dg-latency dg-netem dg-paas-solve dg-keys
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
install(PROGRAMS deploy/netem/dg-netns DESTINATION ${dg_share}/netem COMPONENT tools)
# dg-keys's roles policy, where it looks when it does not run from the source tree.
install(FILES deploy/security/policy.yaml DESTINATION ${dg_share}/security COMPONENT tools)
# dg-netns on PATH too: a relative link to its copy, which dg-latency looks up by that path.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/packaging)
file(CREATE_LINK ../share/deformguide/netem/dg-netns ${PROJECT_BINARY_DIR}/packaging/dg-netns SYMBOLIC)
install(FILES ${PROJECT_BINARY_DIR}/packaging/dg-netns DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME deformguide)
set(CPACK_PACKAGE_VENDOR deformguide)
set(CPACK_PACKAGE_CONTACT "deformguide maintainers <deformguide@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_COMPONENTS_ALL common agent ground tools)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # deformguide-agent_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# Depends from the libraries the binaries link (dpkg-shlibdeps: libfastrtps2.9, liboctomap1.9 …).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)

# No CPACK_PACKAGE_DESCRIPTION_SUMMARY: CPackDeb would prepend it; each first line is the summary.
set(CPACK_DEBIAN_COMMON_DESCRIPTION "deformguide: QoS profiles, settings, service user and dg-ctl
Shared by every host of a deformguide swarm: the Fast DDS QoS profiles, /etc/deformguide/deformguide.env
(domain, profile, discovery server) and dg-ctl, the command line for events, goals and topic echo.")
set(CPACK_DEBIAN_AGENT_DESCRIPTION "deformguide: per-drone planner (dg-agent)
dg-agent and its systemd unit dg-agent@.service; enable dg-agent@N on drone N.")
set(CPACK_DEBIAN_GROUND_DESCRIPTION "deformguide: ground station services
dg-mapper, dg-paas, dg-guidance, dg-record and dg-report with their systemd units, dg-viz (the swarm
live over the Foxglove WebSocket protocol), dg-ros2 (the swarm as ROS 2 topics), and the unit of the Fast DDS discovery server that the 5g profile needs.")
set(CPACK_DEBIAN_TOOLS_DESCRIPTION "deformguide: emulation, measurement and benchmark tools
dg-launch, dg-sim, dg-run, dg-bench, dg-latency, dg-netem, dg-netns, dg-paas-solve, and dg-keys with its roles policy.")
set(CPACK_COMPONENT_AGENT_DEPENDS common)
set(CPACK_COMPONENT_GROUND_DEPENDS common)
# dg-launch starts the agent and ground programs installed beside it.
set(CPACK_COMPONENT_TOOLS_DEPENDS common agent ground)

set(dg_control ${PROJECT_SOURCE_DIR}/deploy/debian)
set(CPACK_DEBIAN_COMMON_PACKAGE_CONTROL_EXTRA ${dg_control}/common/conffiles ${dg_control}/common/postinst)
set(CPACK_DEBIAN_AGENT_PACKAGE_CONTROL_EXTRA ${dg_control}/units/postinst ${dg_control}/units/prerm
  ${dg_control}/units/postrm)
set(CPACK_DEBIAN_GROUND_PACKAGE_CONTROL_EXTRA ${CPACK_DEBIAN_AGENT_PACKAGE_CONTROL_EXTRA})
# The discovery server's unit runs fast-discovery-server; the tools' dg-netns runs ip and iptables.
set(CPACK_DEBIAN_GROUND_PACKAGE_DEPENDS "fastdds-tools (>= 2.9)")
set(CPACK_DEBIAN_TOOLS_PACKAGE_DEPENDS "iproute2, iptables, openssl")
set(CPACK_DEBIAN_COMMON_PACKAGE_DEPENDS "systemd")
include(CPack)
