// dg-netem: one direction of an emulated link (design.md §8) on a device of this network namespace —
// what this host sends through it is delayed, jittered, rate-limited and dropped per a profile.
// deploy/netem/dg-netns starts one in every host namespace, so each direction has its own delay.
#include <CLI/CLI.hpp>
#include <net/if.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "emulator.hpp"
#include "netem/link.hpp"
#include "util/process.hpp"

using namespace dg;

int main(int argc, char** argv) {
  CLI::App app{
      "dg-netem: emulate a link on DEV's outgoing IPv4 traffic (delay, jitter, loss, rate) with the\n"
      "kernel's netem when it has one, else in userspace through NFQUEUE. Prints `ready` once the\n"
      "link is emulated; SIGINT/SIGTERM removes what it installed and lets held packets go."};
  util::ProcessOptions process;
  util::add_process_options(app, process);
  std::string profile_name = "none", dev = "eth0", backend = "auto";
  double delay = -1, jitter = -1, loss = -1, rate = -1;
  std::uint64_t seed = 1;
  int queue = 0;
  app.add_option("--profile", profile_name, std::string("link profile: ") + netem::kProfileNames)
      ->capture_default_str();
  app.add_option("--delay", delay, "ms, mean one-way delay (overrides the profile's)");
  app.add_option("--jitter", jitter, "ms, delay uniform in delay ± jitter");
  app.add_option("--loss", loss, "%, packets dropped at random");
  app.add_option("--rate", rate, "Mbit/s, serialization rate; 0: unlimited");
  app.add_option("--seed", seed, "seed of the loss and jitter draws (nfqueue): same seed, same traffic, same fate")
      ->capture_default_str();
  app.add_option("--dev", dev, "device whose outgoing traffic is emulated")->capture_default_str();
  app.add_option("--queue", queue, "NFQUEUE number (per network namespace)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--backend", backend, "auto: tc netem if the kernel has it, else nfqueue")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "tc", "nfqueue"}));
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;

  auto profile = netem::find_profile(profile_name);
  if (!profile) {
    std::fprintf(stderr, "dg-netem: --profile %s: unknown link profile; known: %s\n", profile_name.c_str(),
                 netem::kProfileNames);
    return 2;
  }
  if (delay >= 0 || jitter >= 0 || loss >= 0 || rate >= 0) profile->name = "custom";
  if (delay >= 0) profile->delay_ms = delay;
  if (jitter >= 0) profile->jitter_ms = jitter;
  if (loss >= 0) profile->loss = loss / 100;
  if (rate >= 0) profile->rate_mbit = rate;
  if (const std::string why = netem::check(*profile); !why.empty()) {
    std::fprintf(stderr, "dg-netem: %s\n", why.c_str());
    return 2;
  }
  if (if_nametoindex(dev.c_str()) == 0) {
    std::fprintf(stderr, "dg-netem: --dev %s: no such device in this network namespace\n", dev.c_str());
    return 2;
  }

  return util::run_main("dg-netem", process, [&] {
    if (backend != "nfqueue" && netem::tc_available(dev, *profile)) {
      spdlog::info("{} on {} with tc netem: {}", profile->name, dev, netem::describe(*profile));
      return netem::run_tc(dev);
    }
    if (backend == "tc")
      throw std::runtime_error("tc qdisc add dev " + dev + " root netem failed (no netem in this kernel?)");
    spdlog::info("{} on {} in userspace (NFQUEUE {}, seed {}): {}", profile->name, dev, queue, seed,
                 netem::describe(*profile));
    return netem::run_nfqueue(dev, queue, netem::Link(*profile, seed));
  });
}
