// The processes whose algorithms are still to come (DESIGN §2): each joins the domain with its QoS
// profile, says which issue fills it, and leaves cleanly on SIGINT/SIGTERM. Built once per name.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "Common.h"
#include "dds/node.hpp"
#include "util/process.hpp"

using namespace dg;

int main(int argc, char** argv) {
  CLI::App app{DG_SERVICE_NAME ": " DG_SERVICE_ROLE " (skeleton: joins the domain and waits; " DG_SERVICE_ISSUE ")"};
  util::ProcessOptions process;
  util::add_process_options(app, process);
  CLI11_PARSE(app, argc, argv);
  return util::run_main(DG_SERVICE_NAME, process, [] {
    dds::Participant node(dds::NodeOptions(DG_SERVICE_NAME, DG_SERVICE_SENDER));
    spdlog::info("joined DDS domain {} with profile '{}'; {}", node.domain(), node.profile(), DG_SERVICE_ISSUE);
    while (util::sleep_while_running(std::chrono::seconds(1))) {
    }
    return 0;
  });
}
