#include "security/policy.hpp"

#include <filesystem>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

#include "limits/limits.hpp"
#include "util/yaml.hpp"

namespace dg::security {

namespace {

constexpr const char* kOrganisation = "deformguide";

// Topic names go into XML unescaped, and a permissions topic is an fnmatch pattern: only the
// characters of the project's names, no wildcards.
bool plain_topic(const std::string& t) {
  return t.size() > 3 && t.rfind("dg/", 0) == 0 &&
         std::all_of(t.begin(), t.end(), [](unsigned char c) { return std::isalnum(c) || c == '/' || c == '_'; });
}

std::vector<Grant> grants(const util::Yaml& list) {
  std::vector<Grant> out;
  for (std::size_t i = 0; i < list.size_at_most(64, "topics"); ++i) {
    const util::Yaml g = list.at(i);
    g.only_keys({"topic", "partition"});
    Grant grant{g["topic"].as<std::string>()};
    if (!plain_topic(grant.topic))
      g["topic"].fail("'" + grant.topic + "' is not a topic name (dg/..., letters, digits, / and _)");
    if (g.has("partition")) {
      const std::string p = g["partition"].as<std::string>();
      if (p == "own")
        grant.partition = Grant::Partition::Own;
      else if (p == "any")
        grant.partition = Grant::Partition::Any;
      else
        g["partition"].fail("expected own or any, got '" + p + "'");
    }
    out.push_back(grant);
  }
  return out;
}

Policy from_yaml(const util::Yaml& root) {
  root.only_keys({"roles"});
  const util::Yaml roles = root["roles"];
  if (!roles.is_map()) roles.fail("expected a map of roles");
  Policy policy;
  for (const std::string& name : roles.keys()) {
    const util::Yaml r = roles[name];
    // The name becomes a keystore directory and a certificate's common name.
    if (name.empty() ||
        !std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::islower(c) || c == '_'; }))
      r.fail("a role's name is lowercase letters and _");
    r.only_keys({"publish", "subscribe"});
    Role role;
    if (r.has("publish")) role.publish = grants(r["publish"]);
    if (r.has("subscribe")) role.subscribe = grants(r["subscribe"]);
    if (role.publish.empty() && role.subscribe.empty()) r.fail("a role must publish or subscribe something");
    policy.roles[name] = role;
  }
  if (policy.roles.empty()) roles.fail("no roles");
  return policy;
}

std::vector<std::string> partitions_of(const Grant& g, const Drones& drones) {
  switch (g.partition) {
    case Grant::Partition::Own: {
      std::vector<std::string> out;
      for (int id : drones) out.push_back("agent/" + std::to_string(id));
      return out;
    }
    case Grant::Partition::Any:
      return {"*"};
    case Grant::Partition::None:
      break;
  }
  return {};
}

void criteria(std::ostringstream& x, const char* kind, const std::vector<Grant>& list, const Drones& drones) {
  // One criteria per grant: a criteria's topics and partitions combine every with every.
  for (const Grant& g : list) {
    x << "        <" << kind << ">\n          <topics><topic>" << g.topic << "</topic></topics>\n";
    const auto partitions = partitions_of(g, drones);
    if (!partitions.empty()) {
      x << "          <partitions>";
      for (const auto& p : partitions) x << "<partition>" << p << "</partition>";
      x << "</partitions>\n";
    }
    x << "        </" << kind << ">\n";
  }
}

std::string iso8601(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char out[32];
  std::strftime(out, sizeof out, "%Y-%m-%dT%H:%M:%S", &tm);
  return out;
}

const char* kDomains = "<domains><id_range><min>0</min><max>232</max></id_range></domains>";
static_assert(kMaxDomain == 232, "kDomains spells kMaxDomain out");

}  // namespace

bool Role::needs_id() const {
  for (const auto* list : {&publish, &subscribe})
    for (const Grant& g : *list)
      if (g.partition == Grant::Partition::Own) return true;
  return false;
}

Policy Policy::load(const std::string& path) { return from_yaml(util::Yaml::load_file(path)); }
Policy Policy::parse(const std::string& text, const std::string& name) {
  return from_yaml(util::Yaml::parse(text, name));
}

const Role& Policy::role(const std::string& name) const {
  const auto it = roles.find(name);
  if (it != roles.end()) return it->second;
  std::string known;
  for (const auto& [n, r] : roles) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown role '" + name + "' (the policy has " + known + ")");
}

std::string Policy::default_path() {
  return std::filesystem::exists(DG_SOURCE_POLICY) ? DG_SOURCE_POLICY : "/usr/share/deformguide/security/policy.yaml";
}

Validity validity(std::time_t from, int days) {
  return {iso8601(from), iso8601(from + static_cast<std::time_t>(days) * 86400)};
}

std::string participant_name(const Policy& policy, const std::string& role, const Drones& drones) {
  const bool needs_id = policy.role(role).needs_id();
  if (needs_id && drones.empty())
    throw std::invalid_argument("role " + role + " is enrolled per drone: give --id or --ids");
  if (!needs_id && !drones.empty())
    throw std::invalid_argument("role " + role + " has no partition of its own: no --id or --ids");
  if (drones.empty()) return role;
  for (std::size_t i = 0; i < drones.size(); ++i) {
    if (drones[i] < 0 || drones[i] > limits::kMaxAgentId)
      throw std::invalid_argument("drone " + std::to_string(drones[i]) + " is outside 0.." +
                                  std::to_string(limits::kMaxAgentId));
    if (i > 0 && drones[i] != drones[i - 1] + 1)
      throw std::invalid_argument("the drones of one participant must be consecutive");
  }
  const std::string first = role + "-" + std::to_string(drones.front());
  return drones.size() == 1 ? first : first + "-" + std::to_string(drones.back());
}

std::string certificate_subject(const std::string& name) { return std::string("/O=") + kOrganisation + "/CN=" + name; }
std::string subject_name(const std::string& name) { return "CN=" + name + ", O=" + kOrganisation; }

std::string governance_xml() {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
       "      "
    << kDomains
    << "\n"
       "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
       "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string permissions_xml(const Policy& policy, const std::string& role, const Drones& drones,
                            const Validity& validity) {
  const std::string name = participant_name(policy, role, drones);
  const Role& r = policy.role(role);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
       "  <permissions>\n"
       "    <grant name=\""
    << name
    << "\">\n"
       "      <subject_name>"
    << subject_name(name)
    << "</subject_name>\n"
       "      <validity>\n"
       "        <not_before>"
    << validity.not_before
    << "</not_before>\n"
       "        <not_after>"
    << validity.not_after
    << "</not_after>\n"
       "      </validity>\n"
       "      <allow_rule>\n"
       "        "
    << kDomains << "\n";
  criteria(x, "publish", r.publish, drones);
  criteria(x, "subscribe", r.subscribe, drones);
  x << "      </allow_rule>\n"
       "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x.str();
}

}  // namespace dg::security
