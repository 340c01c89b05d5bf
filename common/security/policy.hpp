#pragma once
// The roles policy (deploy/security/policy.yaml) and the DDS-Security XML made from it: the
// domain's governance and one participant's permissions. A role lists the topics it may publish
// and subscribe; per-drone topics name the partition too, so that drone 3 may write its trajectory
// in agent/3 and nowhere else.
#include <ctime>
#include <map>
#include <string>
#include <vector>

namespace dg::security {

// The domains a permissions grant and the governance cover: every domain a participant may use.
inline constexpr int kMaxDomain = 232;

struct Grant {
  enum class Partition { None, Own, Any };
  std::string topic;
  Partition partition = Partition::None;
};

struct Role {
  std::vector<Grant> publish;
  std::vector<Grant> subscribe;
  // A role with a partition of its own (a drone) is enrolled per id.
  bool needs_id() const;
};

struct Policy {
  std::map<std::string, Role> roles;
  // deploy/security/policy.yaml beside the sources, else the installed one.
  static std::string default_path();
  // Throw util::ConfigError naming the file, the key and the reason.
  static Policy load(const std::string& path);
  static Policy parse(const std::string& text, const std::string& name);
  // The role by name; throws std::invalid_argument naming the known ones.
  const Role& role(const std::string& name) const;
};

// When a grant holds: "2026-01-01T00:00:00" (UTC), as the permissions document writes it.
struct Validity {
  std::string not_before;
  std::string not_after;
};
// From `from` for `days` days.
Validity validity(std::time_t from, int days);

// The drones a participant of a role with ids serves, in increasing order: one (a dg-agent of one
// drone) or a consecutive range (a dg-agent host of drones A..B); empty for a role without ids.
using Drones = std::vector<int>;
// "drone-3" (or "drone-3-7" for drones 3..7) for a role with ids, else the role's name: the
// participant's directory in a keystore and its certificate's common name. Throws
// std::invalid_argument for missing, needless, out-of-range (limits::kMaxAgentId) or not
// consecutive ids.
std::string participant_name(const Policy& policy, const std::string& role, const Drones& drones);
// The certificate subject as openssl -subj takes it, and the same in RFC 2253 order, which is how
// Fast DDS compares a permissions grant's subject_name with the certificate.
std::string certificate_subject(const std::string& name);
std::string subject_name(const std::string& name);

// Discovery, liveliness and payloads encrypted, RTPS messages signed, only authenticated
// participants that hold permissions for the domain.
std::string governance_xml();
// The permissions of one participant: its role's grants, its drones' partitions as its own.
std::string permissions_xml(const Policy& policy, const std::string& role, const Drones& drones,
                            const Validity& validity);

}  // namespace dg::security
