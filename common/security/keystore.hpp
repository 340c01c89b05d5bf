#pragma once
// Where a keystore keeps what (docs/security.md): dg-keys writes this layout, dg_dds reads it.
//
//   DIR/ca/identity_ca.pem, identity_ca.key      signs the participants' certificates
//   DIR/ca/permissions_ca.pem, permissions_ca.key signs governance and permissions
//   DIR/ca/identity_crl.pem                       the revoked certificates (dg-keys revoke)
//   DIR/governance.p7s                            the domain's rules, signed
//   DIR/NAME/cert.pem, key.pem, permissions.p7s   one participant: drone-3, ground, operator...
//   DIR/revoked                                   the names revoked, one a line
#include <string>

namespace dg::security {

struct Keystore {
  std::string dir;

  std::string ca_dir() const { return dir + "/ca"; }
  std::string identity_ca() const { return ca_dir() + "/identity_ca.pem"; }
  std::string identity_ca_key() const { return ca_dir() + "/identity_ca.key"; }
  std::string permissions_ca() const { return ca_dir() + "/permissions_ca.pem"; }
  std::string permissions_ca_key() const { return ca_dir() + "/permissions_ca.key"; }
  std::string identity_crl() const { return ca_dir() + "/identity_crl.pem"; }
  std::string governance() const { return dir + "/governance.p7s"; }
  std::string revoked() const { return dir + "/revoked"; }
  std::string participant(const std::string& name) const { return dir + "/" + name; }
  std::string certificate(const std::string& name) const { return participant(name) + "/cert.pem"; }
  std::string private_key(const std::string& name) const { return participant(name) + "/key.pem"; }
  std::string permissions(const std::string& name) const { return participant(name) + "/permissions.p7s"; }
};

}  // namespace dg::security
