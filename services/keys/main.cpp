// dg-keys: the keystore of a secured swarm (docs/security.md): its CAs, every participant's key,
// certificate and permissions, the governance, and revocation.
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <spdlog/spdlog.h>

#include "keys/keys.hpp"
#include "util/process.hpp"
#include "util/yaml.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-keys: the CAs, certificates, permissions and governance of a DDS-Security keystore"};
  app.require_subcommand(1);
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  std::string dir, name, role, policy_file = dg::security::Policy::default_path();
  dg::security::Drones drones;
  int days = 365, ca_days = 3650;
  const auto day_range = CLI::Range(1, 3650);

  auto* init = app.add_subcommand("init", "make the identity CA and the permissions CA (ECDSA P-256)");
  init->add_option("dir", dir, "keystore directory")->required();
  init->add_option("--days", ca_days, "how long the CAs are valid")->capture_default_str()->check(day_range);

  auto* enroll = app.add_subcommand("enroll", "a participant's key, certificate and signed permissions");
  enroll->add_option("dir", dir, "keystore directory")->required();
  enroll->add_option("--role", role, "drone, ground, operator, recorder, sim or latency (the policy's roles)")
      ->required();
  dg::util::add_drone_options(*enroll, drones, "flies (a role with ids: drone)");
  enroll->add_option("--days", days, "how long the certificate and permissions are valid")
      ->capture_default_str()
      ->check(day_range);
  enroll->add_option("--policy", policy_file, "roles policy")->capture_default_str();

  auto* governance = app.add_subcommand("governance", "write and sign the domain's governance");
  governance->add_option("dir", dir, "keystore directory")->required();

  auto* list = app.add_subcommand("list", "the participants, their state and certificate expiry");
  list->add_option("dir", dir, "keystore directory")->required();

  std::string dest, owner;
  std::vector<std::string> names;
  auto* install = app.add_subcommand("install", "copy what a host needs to speak as NAME..., without the CA keys");
  install->add_option("dir", dir, "keystore directory")->required();
  install->add_option("dest", dest, "the host's keystore, e.g. /etc/deformguide/keys")->required();
  install->add_option("names", names, "participants, e.g. drone-3 (or ground recorder)")->required();
  install->add_option("--owner", owner, "user to own DEST and its files (the services' user: deformguide)");

  auto* revoke = app.add_subcommand("revoke", "remove a participant's permissions and revoke its certificate");
  revoke->add_option("dir", dir, "keystore directory")->required();
  revoke->add_option("name", name, "participant, e.g. drone-3")->required();

  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  umask(077);  // keys, certificates and permissions readable by their owner only
  try {
    dg::util::init_process("dg-keys", process);
    if (*init) dg::keys::init(dir, ca_days);
    if (*enroll) {
      const auto policy = dg::security::Policy::load(policy_file);
      std::printf("%s\n", dg::keys::enroll(dir, policy, role, drones, days).c_str());
    }
    if (*governance) dg::keys::governance(dir);
    if (*list) std::fputs(dg::keys::list(dir).c_str(), stdout);
    if (*install) dg::keys::install(dir, dest, names, owner);
    if (*revoke) dg::keys::revoke(dir, name);
    return 0;
  } catch (const std::runtime_error& e) {  // a missing or expired CA, a bad policy file, a file not written
    spdlog::error("{}", e.what());
  } catch (const std::invalid_argument& e) {  // an unknown role, a missing or needless id
    spdlog::error("{}", e.what());
  }
  return 2;
}
