// dg-latency: point-cloud ping-pong over DDS, one-way latency per cloud size (issue 9; paper V-E).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <optional>

#include "PointCloud.h"
#include "netem/netns.hpp"
#include "latency/ping.hpp"
#include "netem/link.hpp"
#include "security/make_keystore.hpp"
#include "util/file.hpp"
#include "util/process.hpp"

using namespace dg;

namespace {

// Sizes from "100,500,2000"; empty with a message in `error` when one is not a whole number in
// [1, max_points()].
std::vector<int> parse_points(const std::string& list, std::string& error) {
  std::vector<int> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || v < 1 || v > latency::max_points()) {
      error = "--points: '" + item + "' is not a cloud size; each must be a whole number in [1, " +
              std::to_string(latency::max_points()) + "] (at most " + std::to_string(latency::kMaxParts) +
              " samples of MAX_CLOUD_POINTS = " + std::to_string(msg::MAX_CLOUD_POINTS) + ", idl/PointCloud.idl)";
      return {};
    }
    out.push_back(static_cast<int>(v));
  }
  if (out.empty()) error = "--points: give at least one cloud size, e.g. --points 100,2000";
  return out;
}

// --secure: a keystore of the run's own in a fresh temporary folder, made by dg-keys beside this
// binary, with one identity of the policy's `latency` role that the pinger and its echo both use.
// Empty (logged) when dg-keys failed.
std::string make_keystore() {
  char tmpl[] = "/tmp/dg-latency-keys-XXXXXX";
  if (!mkdtemp(tmpl)) return "";
  const std::string dir = tmpl;
  const auto keys_tool = std::filesystem::read_symlink("/proc/self/exe").parent_path() / "dg-keys";
  if (!security::make_keystore(keys_tool, dir + "/keys", {{"--role", "latency"}}, dir + "/dg-keys.log")) return "";
  return dir + "/keys";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dg-latency: one-way DDS latency of point clouds, ping-pong with an echo peer.\n"
      "One-way = round trip / 2 on the pinger's clock. DDS domain and QoS profile come from\n"
      "DG_DOMAIN and DG_PROFILE (default 0, local)."};
  util::ProcessOptions process;
  util::add_process_options(app, process);
  latency::PingOptions options;
  std::string points = "100,500,1000,2000", link = "none", qos = "tuned", json_path, svg_path;
  bool echo = false, external_echo = false;
  int parent_pid = 0;
  app.add_option("--points", points,
                 "cloud sizes, comma separated, each in [1, 20000]; above 2000 a cloud travels as several samples")
      ->capture_default_str();
  app.add_option("--samples", options.samples, "measured round trips per size")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--warmup", options.warmup, "round trips per size before those, not counted")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", options.timeout_s, "s; a pong later than this is a lost sample")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--link", link,
                 std::string("link profile: ") + netem::kProfileNames +
                     "; other than none, pinger and echo run in network namespaces of their own (root)")
      ->capture_default_str();
  app.add_option("--qos", qos, "tuned: the topic table's QoS; default: Fast DDS's default endpoint QoS")
      ->capture_default_str()
      ->check(CLI::IsMember({"tuned", "default"}));
  app.add_option("--json", json_path, "write the rows as JSON to this file");
  app.add_option("--svg", svg_path, "write a plot of latency against cloud size to this file");
  app.add_flag("--echo", echo, "be the echo peer: return every ping as a pong until stopped");
  app.add_flag("--external-echo", external_echo,
               "do not start an echo peer; use the one already on the domain (e.g. on another host)");
  bool secure = false;
  app.add_flag("--secure", secure,
               "both peers under DDS-Security, with a keystore of their own made by dg-keys in a temporary folder "
               "(docs/security.md); against a run without it, the cost of the encryption");
  app.add_option("--parent-pid", parent_pid, "echo: exit when this process is gone")->group("");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;

  if (echo)
    return util::run_main("dg-latency-echo", process, [&] { return latency::echo(qos == "default", parent_pid); });

  std::string error;
  options.points = parse_points(points, error);
  const auto profile = netem::find_profile(link);
  const bool emulated = profile && link != "none";
  if (!profile)
    error = "--link " + link + ": unknown link profile; known: " + netem::kProfileNames;
  else if (emulated && external_echo)
    error = "--link " + link + " runs its own echo in a namespace; --external-echo needs --link none";
  if (!error.empty()) {
    std::fprintf(stderr, "dg-latency: %s\n", error.c_str());
    return 2;
  }
  if (secure && external_echo) {
    std::fprintf(stderr, "dg-latency: --secure makes its own keystore, which an external echo does not have\n");
    return 2;
  }
  std::string keystore;  // removed after the run
  if (secure) {
    keystore = make_keystore();
    if (keystore.empty()) return 1;
    setenv("DG_KEYSTORE", keystore.c_str(), 1);  // the echo inherits both
    setenv("DG_IDENTITY", "latency", 1);
  }
  options.default_qos = qos == "default";
  options.spawn_echo = !external_echo;
  options.log_level = process.log_level;

  if (emulated) {
    // Both peers on `lan`: multicast discovery, which is fine on our private bridge, and UDP over the
    // namespace's only interface (local's shared memory and loopback would never cross the link).
    setenv("DG_PROFILE", "lan", 1);
  }

  const int exit_code = util::run_main("dg-latency", process, [&] {
    std::optional<netem::Netns> netns;
    if (emulated) {
      netns.emplace("dgl", link, 1);
      netns->enter("gs");  // the pinger in the ground station, the echo in drone 1
      options.echo_wrapper = netns->exec_in("d1");
    }
    const auto result = latency::ping(options);
    if (!result) {
      spdlog::warn("interrupted: no results written");
      return 1;
    }
    const auto& rows = result->rows;
    const std::string title =
        "dg-latency, profile " + result->profile + ", " + qos + " QoS, link " + link + (secure ? ", secured" : "");
    std::printf("%s; one-way latency = round trip / 2, ms; %d warm-up round trips per size not counted\n%s",
                title.c_str(), options.warmup, latency::table(rows).c_str());
    if (emulated)
      std::printf("link %s (%s), both directions; configured = delay + serialization at the rate, ms\n%s", link.c_str(),
                  netem::describe(*profile).c_str(),
                  latency::link_table(rows, profile->delay_ms, profile->rate_mbit).c_str());
    int code = 0;
    for (const auto& r : rows) {
      if (r.mismatched > 0) std::printf("%d points: %d stale or wrong-size pongs dropped\n", r.points, r.mismatched);
      if (r.samples == 0) {
        spdlog::error("{} points: no pong came back", r.points);
        code = 1;
      }
    }
    std::fflush(stdout);
    auto json = latency::to_json(rows);
    if (emulated)
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const double c = latency::configured_ms(profile->delay_ms, profile->rate_mbit, rows[i].points);
        json[i]["link"] = link;
        json[i]["configured_ms"] = std::round(c * 1000) / 1000;
        json[i]["within_10pct"] = latency::within_10pct(rows[i], c);
      }
    if (!json_path.empty() && !util::write_file(json_path, json.dump(2) + "\n")) code = 1;
    if (!svg_path.empty() && !util::write_file(svg_path, latency::svg(rows, title))) code = 1;
    return code;
  });
  if (!keystore.empty()) std::filesystem::remove_all(std::filesystem::path(keystore).parent_path());
  return exit_code;
}
