#pragma once
// dg-keys: a keystore's CAs, participants and signed documents, made with the openssl command
// (common/security/keystore.hpp says where each file lives).
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "security/policy.hpp"

namespace dg::keys {

// A refusal the user can fix: a missing CA, an unknown role, an id out of range, an expired CA.
// dg-keys exits 2 with its message.
struct KeysError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The identity CA and the permissions CA (ECDSA P-256), valid `days`; refuses a DIR that has them.
void init(const std::string& dir, int days);
// The participant's key, its certificate from the identity CA and its permissions from `policy`,
// valid `days`. Returns the participant's name (drone-3, or drone-3-7 for a host of drones 3..7).
std::string enroll(const std::string& dir, const security::Policy& policy, const std::string& role,
                   const security::Drones& drones, int days);
// The signed governance.
void governance(const std::string& dir);
// One line a participant: name, certificate expiry, and whether it holds permissions.
std::string list(const std::string& dir);
// What one host needs to speak as each of `names`, copied from the keystore DIR into DEST in the
// same layout: the two CA certificates, the CRL, the governance and each participant's files, never
// a CA's private key. Directories 0700, files 0600, owned by `owner` when given (a user name; the
// services' user on a drone or ground station). Refuses a name not enrolled, revoked or expired,
// and a DEST that is the keystore itself; files of another name already in DEST stay.
void install(const std::string& dir, const std::string& dest, const std::vector<std::string>& names,
             const std::string& owner);
// Deletes the participant's permissions, records it in DIR/revoked and adds its certificate to
// the identity CRL, so that participants loading that CRL refuse it.
void revoke(const std::string& dir, const std::string& name);

}  // namespace dg::keys
