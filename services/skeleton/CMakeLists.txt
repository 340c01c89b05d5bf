# dg_skeleton(NAME SENDER ROLE ISSUE): a process of DESIGN §2 that is not built yet.
function(dg_skeleton name sender role issue)
  add_executable(${name} main.cpp)
  target_link_libraries(${name} PRIVATE dg_dds CLI11::CLI11)
  target_compile_definitions(${name} PRIVATE DG_SERVICE_NAME="${name}" DG_SERVICE_SENDER=${sender}
    DG_SERVICE_ROLE="${role}" DG_SERVICE_ISSUE="${issue}")
endfunction()


dg_skeleton(dg-launch dg::msg::SENDER_LAUNCH "starts and supervises a scenario's processes" "the launcher comes with issue 9")
