#include "keys/keys.hpp"

#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "security/keystore.hpp"
#include "util/file.hpp"
#include "util/process.hpp"

namespace dg::keys {

namespace fs = std::filesystem;
using security::Keystore;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `openssl ARGS`; what it printed, or a KeysError with its last line when it fails.
std::string openssl(const Keystore& ks, std::vector<std::string> args) {
  const std::string log = ks.dir + "/.openssl.log";
  args.insert(args.begin(), "openssl");
  const int code = util::run_command_logged(args, log);
  std::string out = read_text(log);
  fs::remove(log);
  if (code == 0) return out;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  throw KeysError("openssl " + args[1] + " failed (exit " + std::to_string(code) +
                  "): " + out.substr(out.rfind('\n') == std::string::npos ? 0 : out.rfind('\n') + 1));
}

bool expired(const std::string& certificate) {
  return util::run_command({"openssl", "x509", "-noout", "-checkend", "0", "-in", certificate}) != 0;
}

void require_ca(const std::string& certificate, const std::string& key, const std::string& what) {
  for (const auto& f : {certificate, key})
    if (!fs::exists(f)) throw KeysError(f + ": no " + what + " (dg-keys init makes it)");
  if (expired(certificate)) throw KeysError(certificate + ": the " + what + " has expired");
}

void write(const std::string& path, const std::string& text) {
  if (!util::write_file(path, text)) throw KeysError("cannot write " + path);
}

// Signed as S/MIME text by the permissions CA: what Fast DDS's Access-Permissions plugin verifies.
void sign(const Keystore& ks, const std::string& xml, const std::string& out) {
  openssl(ks, {"smime", "-sign", "-text", "-in", xml, "-signer", ks.permissions_ca(), "-inkey", ks.permissions_ca_key(),
               "-out", out});
}

void new_key(const Keystore& ks, const std::string& path) {
  openssl(ks, {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", path});
}

std::vector<std::string> revoked_names(const Keystore& ks) {
  std::vector<std::string> names;
  std::istringstream in(read_text(ks.revoked()));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) names.push_back(line);
  return names;
}

bool is_revoked(const Keystore& ks, const std::string& name) {
  const auto names = revoked_names(ks);
  return std::find(names.begin(), names.end(), name) != names.end();
}

// `openssl ca` keeps the identity CA's revocations in a database of its own, which the CRL is made from.
std::string ca_config(const Keystore& ks) { return ks.ca_dir() + "/ca.cnf"; }

void make_crl(const Keystore& ks) {
  openssl(ks, {"ca", "-config", ca_config(ks), "-keyfile", ks.identity_ca_key(), "-cert", ks.identity_ca(), "-gencrl",
               "-out", ks.identity_crl()});
}

}  // namespace

void init(const std::string& dir, int days) {
  const Keystore ks{dir};
  for (const auto& f : {ks.identity_ca(), ks.permissions_ca()})
    if (fs::exists(f)) throw KeysError(f + ": the keystore has its CAs already");
  fs::create_directories(ks.ca_dir());
  for (const auto& [pem, key, cn] : {std::tuple{ks.identity_ca(), ks.identity_ca_key(), "identity CA"},
                                     std::tuple{ks.permissions_ca(), ks.permissions_ca_key(), "permissions CA"}}) {
    new_key(ks, key);
    openssl(ks, {"req", "-x509", "-new", "-key", key, "-subj", std::string("/O=deformguide/CN=") + cn, "-days",
                 std::to_string(days), "-out", pem});
  }
  const std::string ca = fs::absolute(ks.ca_dir()).string();
  write(ca_config(ks), "[ca]\ndefault_ca = dg\n[dg]\ndatabase = " + ca + "/index.txt\ncrlnumber = " + ca +
                           "/crlnumber\ndefault_md = sha256\ndefault_crl_days = " + std::to_string(days) + "\n");
  write(ks.ca_dir() + "/index.txt", "");
  write(ks.ca_dir() + "/crlnumber", "01\n");
  make_crl(ks);  // empty: every participant can load it from the start
}

std::string enroll(const std::string& dir, const security::Policy& policy, const std::string& role,
                   const security::Drones& drones, int days) {
  const Keystore ks{dir};
  const std::string name = security::participant_name(policy, role, drones);
  require_ca(ks.identity_ca(), ks.identity_ca_key(), "identity CA");
  require_ca(ks.permissions_ca(), ks.permissions_ca_key(), "permissions CA");
  if (is_revoked(ks, name)) throw KeysError(name + " is revoked (" + ks.revoked() + ")");
  fs::create_directories(ks.participant(name));
  const std::string request = ks.participant(name) + "/cert.csr";
  new_key(ks, ks.private_key(name));
  openssl(ks,
          {"req", "-new", "-key", ks.private_key(name), "-subj", security::certificate_subject(name), "-out", request});
  openssl(ks, {"x509", "-req", "-in", request, "-CA", ks.identity_ca(), "-CAkey", ks.identity_ca_key(), "-CAserial",
               ks.ca_dir() + "/identity_ca.srl", "-CAcreateserial", "-days", std::to_string(days), "-out",
               ks.certificate(name)});
  fs::remove(request);
  const std::string xml = ks.participant(name) + "/permissions.xml";
  write(xml, security::permissions_xml(policy, role, drones, security::validity(std::time(nullptr), days)));
  sign(ks, xml, ks.permissions(name));
  return name;
}

void governance(const std::string& dir) {
  const Keystore ks{dir};
  require_ca(ks.permissions_ca(), ks.permissions_ca_key(), "permissions CA");
  const std::string xml = dir + "/governance.xml";
  write(xml, security::governance_xml());
  sign(ks, xml, ks.governance());
}

std::string list(const std::string& dir) {
  const Keystore ks{dir};
  if (!fs::is_directory(dir)) throw KeysError(dir + ": no keystore");
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (fs::exists(e.path() / "cert.pem")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string out;
  for (const auto& name : names) {
    std::string end = openssl(ks, {"x509", "-noout", "-enddate", "-in", ks.certificate(name)});
    end = end.substr(end.find('=') + 1);
    end.erase(end.find_last_not_of('\n') + 1);
    const char* state = is_revoked(ks, name)                ? "revoked"
                        : expired(ks.certificate(name))     ? "expired"
                        : !fs::exists(ks.permissions(name)) ? "no permissions"
                                                            : "enrolled";
    out += name + "\t" + state + "\tuntil " + end + "\n";
  }
  return out;
}

void install(const std::string& dir, const std::string& dest, const std::vector<std::string>& names,
             const std::string& owner) {
  const Keystore from{dir}, to{dest};
  for (const std::string& f : {from.identity_ca(), from.permissions_ca(), from.governance()})
    if (!fs::exists(f)) throw KeysError(f + ": missing (dg-keys init and governance make it)");
  if (fs::exists(dest) && fs::equivalent(dir, dest)) throw KeysError(dest + ": is the keystore itself");
  if (names.empty()) throw KeysError("install: name at least one participant");
  for (const std::string& name : names) {
    if (is_revoked(from, name)) throw KeysError(name + " is revoked (" + from.revoked() + ")");
    for (const std::string& f : {from.certificate(name), from.private_key(name), from.permissions(name)})
      if (!fs::exists(f)) throw KeysError(f + ": missing (dg-keys enroll makes it)");
    if (expired(from.certificate(name))) throw KeysError(from.certificate(name) + ": expired");
  }
  std::optional<std::pair<uid_t, gid_t>> ids;
  if (!owner.empty()) {
    const passwd* user = getpwnam(owner.c_str());
    if (!user) throw KeysError("--owner " + owner + ": no such user");
    ids.emplace(user->pw_uid, user->pw_gid);
  }
  const auto own = [&](const std::string& path) {
    if (ids && chown(path.c_str(), ids->first, ids->second) != 0)
      throw KeysError("cannot give " + path + " to " + owner + " (root may)");
  };
  const auto directory = [&](const std::string& path) {
    fs::create_directories(path);
    fs::permissions(path, fs::perms::owner_all);
    own(path);
  };
  const auto copy = [&](const std::string& source, const std::string& target) {
    fs::copy_file(source, target, fs::copy_options::overwrite_existing);
    fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write);
    own(target);
  };
  directory(dest);
  directory(to.ca_dir());
  copy(from.identity_ca(), to.identity_ca());
  copy(from.permissions_ca(), to.permissions_ca());
  if (fs::exists(from.identity_crl())) copy(from.identity_crl(), to.identity_crl());
  copy(from.governance(), to.governance());
  for (const std::string& name : names) {
    directory(to.participant(name));
    copy(from.certificate(name), to.certificate(name));
    copy(from.private_key(name), to.private_key(name));
    copy(from.permissions(name), to.permissions(name));
  }
}

void revoke(const std::string& dir, const std::string& name) {
  const Keystore ks{dir};
  require_ca(ks.identity_ca(), ks.identity_ca_key(), "identity CA");
  if (!fs::exists(ks.certificate(name))) throw KeysError(ks.certificate(name) + ": no such participant");
  if (is_revoked(ks, name)) throw KeysError(name + " is revoked already");
  openssl(ks, {"ca", "-config", ca_config(ks), "-keyfile", ks.identity_ca_key(), "-cert", ks.identity_ca(), "-revoke",
               ks.certificate(name)});
  make_crl(ks);
  fs::remove(ks.permissions(name));
  fs::remove(ks.participant(name) + "/permissions.xml");
  std::ofstream(ks.revoked(), std::ios::app) << name << "\n";
}

}  // namespace dg::keys
