// dg-keys as a user runs it: the files it makes, their modes, and the refusals that exit 2.
#include <gtest/gtest.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "security/keystore.hpp"
#include "temp_keystore.hpp"

namespace dg::test {
namespace {

namespace fs = std::filesystem;

mode_t mode_of(const std::string& path) {
  struct stat st {};
  stat(path.c_str(), &st);
  return st.st_mode & 0777;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Keys, EnrollMakesPrivateSignedFiles) {
  TempKeystore ks("enroll");
  const security::Keystore layout{ks.dir};
  ks.enroll("--role drone --id 3 --days 30");
  ks.enroll("--role operator");
  ASSERT_EQ(dg_keys("governance " + ks.dir).code, 0);
  for (const auto& f : {layout.identity_ca_key(), layout.permissions_ca_key(), layout.private_key("drone-3"),
                        layout.certificate("drone-3"), layout.permissions("drone-3"), layout.governance()}) {
    ASSERT_TRUE(fs::exists(f)) << f;
    EXPECT_EQ(mode_of(f), 0600u) << f;
  }
  // The certificate chains to the identity CA and names the participant as its permissions do.
  EXPECT_EQ(
      run_command_line("openssl verify -CAfile " + layout.identity_ca() + " " + layout.certificate("drone-3")).code, 0);
  EXPECT_TRUE(contains(
      run_command_line("openssl x509 -noout -subject -nameopt RFC2253 -in " + layout.certificate("drone-3")).printed,
      "CN=drone-3,O=deformguide"));
  EXPECT_EQ(run_command_line("openssl smime -verify -text -in " + layout.permissions("drone-3") + " -CAfile " +
                             layout.permissions_ca() + " -out /dev/null")
                .code,
            0);
  const auto listed = dg_keys("list " + ks.dir);
  EXPECT_TRUE(contains(listed.printed, "drone-3\tenrolled")) << listed.printed;
  EXPECT_TRUE(contains(listed.printed, "operator\tenrolled")) << listed.printed;
}

TEST(Keys, RefusalsExit2WithTheReason) {
  TempKeystore ks("refuse");
  const std::string missing = ks.dir + "-none";
  struct Case {
    std::string args, says;
  };
  for (const Case& c :
       {Case{"enroll " + missing + " --role ground", "no identity CA"},
        Case{"governance " + missing, "no permissions CA"},
        Case{"enroll " + ks.dir + " --role pilot", "unknown role 'pilot'"},
        Case{"enroll " + ks.dir + " --role drone --id 4096", "not in range 0 to 4095"},
        Case{"enroll " + ks.dir + " --role drone --id -1", "not in range 0 to 4095"},
        Case{"enroll " + ks.dir + " --role drone", "give --id"},
        Case{"enroll " + ks.dir + " --role ground --id 2", "no --id"},
        Case{"enroll " + ks.dir + " --role ground --days 0", "--days"}, Case{"init " + ks.dir, "has its CAs already"},
        Case{"revoke " + ks.dir + " drone-9", "no such participant"}}) {
    const auto r = dg_keys(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.printed;
    EXPECT_TRUE(contains(r.printed, c.says)) << c.args << "\n" << r.printed;
  }
}

TEST(Keys, ExpiredCaIsRefused) {
  TempKeystore ks("expired");
  const security::Keystore layout{ks.dir};
  // The same CA key, its certificate re-issued already expired (x509 takes -days -1, req does not).
  const std::string key = layout.identity_ca_key();
  ASSERT_EQ(run_command_line("openssl req -new -key " + key +
                             " -subj '/O=deformguide/CN=identity CA' | openssl x509 -req -key " + key +
                             " -days -1 -out " + layout.identity_ca())
                .code,
            0);
  const auto r = dg_keys("enroll " + ks.dir + " --role ground");
  EXPECT_EQ(r.code, 2) << r.printed;
  EXPECT_TRUE(contains(r.printed, "the identity CA has expired")) << r.printed;
}

TEST(Keys, RevokeRemovesPermissionsAndListsTheCertificateInTheCrl) {
  TempKeystore ks("revoke");
  const security::Keystore layout{ks.dir};
  ks.enroll("--role drone --id 2");
  ASSERT_EQ(dg_keys("revoke " + ks.dir + " drone-2").code, 0);
  EXPECT_FALSE(fs::exists(layout.permissions("drone-2")));
  EXPECT_TRUE(contains(dg_keys("list " + ks.dir).printed, "drone-2\trevoked"));
  const std::string serial =
      run_command_line("openssl x509 -noout -serial -in " + layout.certificate("drone-2")).printed;
  const std::string crl = run_command_line("openssl crl -noout -text -in " + layout.identity_crl()).printed;
  EXPECT_TRUE(contains(crl, serial.substr(serial.find('=') + 1, 16))) << crl;
  const auto again = dg_keys("enroll " + ks.dir + " --role drone --id 2");
  EXPECT_EQ(again.code, 2);
  EXPECT_TRUE(contains(again.printed, "drone-2 is revoked")) << again.printed;
}

// A drone gets its own identity and the CAs' certificates, never a CA's key, readable by the
// services' user alone, and flies secured from that copy.
TEST(Keys, InstallCopiesOneHostsIdentityWithoutTheCaKeys) {
  TempKeystore ks("install");
  const security::Keystore from{ks.dir}, to{ks.dir + "-drone3"};
  ks.enroll("--role drone --id 3");
  ks.enroll("--role drone --id 4");
  ks.enroll("--role ground");
  ASSERT_EQ(dg_keys("governance " + ks.dir).code, 0);
  ASSERT_EQ(dg_keys("revoke " + ks.dir + " drone-4").code, 0);
  const bool root = geteuid() == 0;
  const auto r = dg_keys("install " + ks.dir + " " + to.dir + " drone-3" + (root ? " --owner nobody" : ""));
  ASSERT_EQ(r.code, 0) << r.printed;
  for (const auto& f : {to.identity_ca(), to.permissions_ca(), to.identity_crl(), to.governance(),
                        to.certificate("drone-3"), to.private_key("drone-3"), to.permissions("drone-3")}) {
    ASSERT_TRUE(fs::exists(f)) << f;
    EXPECT_EQ(mode_of(f), 0600u) << f;
    if (root) {
      struct stat st {};
      stat(f.c_str(), &st);
      EXPECT_EQ(st.st_uid, getpwnam("nobody")->pw_uid) << f;
    }
  }
  for (const auto& d : {to.dir, to.ca_dir(), to.participant("drone-3")}) EXPECT_EQ(mode_of(d), 0700u) << d;
  EXPECT_FALSE(fs::exists(to.identity_ca_key()));
  EXPECT_FALSE(fs::exists(to.permissions_ca_key()));
  EXPECT_FALSE(fs::exists(to.participant("ground")));
  EXPECT_FALSE(fs::exists(to.participant("drone-4")));
  // The copy is a keystore a participant starts secured from.
  const auto echo = run_command_line("DG_DOMAIN=231 DG_KEYSTORE=" + to.dir + " DG_IDENTITY=drone-3 " + DG_BIN_DIR +
                                     "/dg-ctl echo dg/swarm/event --timeout 0.5");
  EXPECT_EQ(echo.code, 0) << echo.printed;
  EXPECT_FALSE(contains(echo.printed, "DDS-Security off")) << echo.printed;
  struct Case {
    std::string args, says;
  };
  for (const Case& c : {Case{"install " + ks.dir + " " + to.dir + " drone-4", "drone-4 is revoked"},
                        Case{"install " + ks.dir + " " + to.dir + " drone-9", "drone-9/cert.pem: missing"},
                        Case{"install " + ks.dir + " " + ks.dir + " drone-3", "is the keystore itself"},
                        Case{"install " + ks.dir + " " + to.dir + " drone-3 --owner no-such-user", "no such user"}}) {
    const auto refused = dg_keys(c.args);
    EXPECT_EQ(refused.code, 2) << c.args << "\n" << refused.printed;
    EXPECT_TRUE(contains(refused.printed, c.says)) << c.args << "\n" << refused.printed;
  }
  fs::remove_all(to.dir);
}

}  // namespace
}  // namespace dg::test
