// dg-report: a run folder (dg-run --out, dg-record) or a benchmark's JSON as one offline HTML page,
// and a run as MCAP for Foxglove (common/report).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>

#include "report/assets.hpp"
#include "report/html.hpp"
#include "report/mcap_export.hpp"
#include "report/view.hpp"
#include "util/process.hpp"

namespace fs = std::filesystem;
using namespace dg::report;

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!(out << text)) throw std::runtime_error(path + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dg-report: writes RUN_DIR/report.html (plots, snapshots, 3-D replay; offline), and with --mcap "
      "RUN_DIR/run.mcap for Foxglove; with --bench, FILE.html from dg-bench gap|paas|scale or dg-latency JSON"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  std::string input, out;
  bool mcap = false, bench = false;
  app.add_option("input", input, "run folder, or with --bench a benchmark JSON file")->required();
  app.add_flag("--mcap", mcap, "also write RUN_DIR/run.mcap (Foxglove scene, swarm map, DVS, safety, events)");
  app.add_flag("--bench", bench, "INPUT is the JSON of dg-bench gap|paas|scale --json or dg-latency --json");
  app.add_option("-o,--out", out, "the HTML file (default RUN_DIR/report.html, or FILE.html beside FILE.json)");
  app.callback([&] {
    if (mcap && bench) throw CLI::ValidationError("--mcap", "a benchmark has no MCAP: use --mcap with a run folder");
  });
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  return dg::util::run_main("dg-report", process, [&] {
    try {
      if (bench) {
        const std::string html = out.empty() ? fs::path(input).replace_extension(".html").string() : out;
        write_text(html, html_page(bench_view(input), read_asset("report.js")));
        spdlog::info("wrote {}", html);
        return 0;
      }
      const Run run = read_run(input);
      fs::path folder = fs::absolute(input).lexically_normal();
      if (folder.filename().empty()) folder = folder.parent_path();  // "run/"
      const std::string html = out.empty() ? (fs::path(input) / "report.html").string() : out;
      write_text(html, html_page(run_view(run, folder.filename().string()), read_asset("report.js")));
      spdlog::info("wrote {}", html);
      if (mcap) {
        const std::string file = (fs::path(input) / "run.mcap").string();
        write_mcap(run, {read_asset("foxglove/SceneUpdate.json"), read_asset("foxglove/PointCloud.json")}, file);
        spdlog::info("wrote {}", file);
      }
      return 0;
    } catch (const InputError& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  });
}
