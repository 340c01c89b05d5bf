# dg-netem: the link emulator's adapter to the kernel (tc netem or NFQUEUE); the scheduling is common/netem.
pkg_check_modules(NETFILTER_QUEUE REQUIRED IMPORTED_TARGET libnetfilter_queue)
add_executable(dg-netem main.cpp emulator.cpp)
target_link_libraries(dg-netem PRIVATE dg_netem dg_util PkgConfig::NETFILTER_QUEUE CLI11::CLI11 spdlog::spdlog)
