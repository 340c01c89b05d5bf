// DDS-Security on the wire: secured participants, made from a keystore dg-keys generates, against
// plain ones, a drone speaking out of turn, a foreign CA and an expired certificate. Each case:
// a secure-peer process writes 40 samples; a reader here counts what it accepted.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "dds/node.hpp"
#include "dds/samples.hpp"
#include "security/keystore.hpp"
#include "support/child.hpp"
#include "support/file.hpp"
#include "support/shm_cleanup.hpp"
#include "temp_keystore.hpp"

namespace dg::test {
namespace {

using namespace std::chrono_literals;

// A keystore with its governance and a recorder, on a domain of the test's own.
struct Swarm {
  explicit Swarm(const std::string& tag, int salt) : keys(tag) {
    private_domain(salt);
    unsetenv("DG_KEYSTORE");
    unsetenv("DG_IDENTITY");
    EXPECT_EQ(dg_keys("governance " + keys.dir).code, 0);
    keys.enroll("--role recorder");
  }
  dds::NodeOptions as(const std::string& identity) const {
    dds::NodeOptions o("test-reader", msg::SENDER_TEST);
    o.keystore = keys.dir;
    o.identity = identity;
    return o;
  }
  TempKeystore keys;
  ShmCleanup shm;
};

struct PeerRun {
  int code = -1;  // secure-peer's exit code
};

// secure-peer `args` as `identity` of `keystore` (plain when empty), to its end.
PeerRun peer(const std::vector<std::string>& args, const std::string& keystore, const std::string& identity) {
  if (keystore.empty()) {
    unsetenv("DG_KEYSTORE");
    unsetenv("DG_IDENTITY");
  } else {
    setenv("DG_KEYSTORE", keystore.c_str(), 1);
    setenv("DG_IDENTITY", identity.c_str(), 1);
  }
  Child child("secure-peer", args);
  unsetenv("DG_KEYSTORE");
  unsetenv("DG_IDENTITY");
  const auto code = child.wait(30s);
  std::this_thread::sleep_for(300ms);  // the last samples in flight
  return {code.value_or(-1)};
}

template <class R>
std::uint64_t heard(const R& reader) {
  return reader->accepted() + reader->dropped();
}

TEST(SecureDds, PlainParticipantHearsNothingOfSecuredOnes) {
  Swarm swarm("plain-reader", 11);
  swarm.keys.enroll("--role operator");
  dds::Participant plain({"test-plain", msg::SENDER_TEST});
  dds::Participant recorder(swarm.as("recorder"));
  auto overheard = plain.reader(dds::topic::SwarmEvent, [](const msg::SwarmEvent&) {});
  auto delivered = recorder.reader(dds::topic::SwarmEvent, [](const msg::SwarmEvent&) {});
  EXPECT_EQ(peer({"event"}, swarm.keys.dir, "operator").code, 0);
  EXPECT_GT(delivered->accepted(), 0u) << "the secured writer reached no secured reader";
  EXPECT_EQ(heard(overheard), 0u);
}

TEST(SecureDds, PlainParticipantInjectsNothingIntoSecuredOnes) {
  Swarm swarm("plain-writer", 12);
  dds::Participant plain({"test-plain", msg::SENDER_TEST});
  dds::Participant recorder(swarm.as("recorder"));
  auto control = plain.reader(dds::topic::SwarmEvent, [](const msg::SwarmEvent&) {});
  auto secured = recorder.reader(dds::topic::SwarmEvent, [](const msg::SwarmEvent&) {});
  EXPECT_EQ(peer({"event"}, "", "").code, 0);
  EXPECT_GT(control->accepted(), 0u) << "the plain writer reached no plain reader";
  EXPECT_EQ(heard(secured), 0u);
}

TEST(SecureDds, DroneWritesOnlyItsOwnTrajectory) {
  Swarm swarm("drone", 13);
  swarm.keys.enroll("--role drone --id 3");
  dds::Participant recorder(swarm.as("recorder"));
  std::atomic<int> of_4{0}, of_3{0};
  auto plans = recorder.reader(dds::topic::AgentTrajectory,
                               [&](const msg::AgentTrajectory& m) { ++(m.agent() == 4 ? of_4 : of_3); });
  auto events = recorder.reader(dds::topic::SwarmEvent, [](const msg::SwarmEvent&) {});
  // Fast DDS refuses drone 3 the writers its permissions do not grant: nothing goes out.
  EXPECT_EQ(peer({"trajectory", "4"}, swarm.keys.dir, "drone-3").code, 3);
  EXPECT_EQ(peer({"event"}, swarm.keys.dir, "drone-3").code, 3);
  EXPECT_EQ(of_4.load(), 0);
  EXPECT_EQ(heard(events), 0u);
  EXPECT_EQ(peer({"trajectory", "3"}, swarm.keys.dir, "drone-3").code, 0);
  EXPECT_GT(of_3.load(), 0) << "drone 3's own trajectory did not arrive";
}

TEST(SecureDds, CertificateOfAnotherCaIsRefused) {
  Swarm swarm("home", 14);
  TempKeystore foreign("foreign");
  ASSERT_EQ(dg_keys("governance " + foreign.dir).code, 0);
  foreign.enroll("--role operator");
  dds::Participant recorder(swarm.as("recorder"));
  auto events = recorder.reader(dds::topic::SwarmEvent, [](const msg::SwarmEvent&) {});
  EXPECT_EQ(peer({"event"}, foreign.dir, "operator").code, 0);  // it runs, and nobody listens
  EXPECT_EQ(heard(events), 0u);
}

TEST(SecureDds, ExpiredCertificateIsRefused) {
  Swarm swarm("expired", 15);
  swarm.keys.enroll("--role operator");
  const security::Keystore ks{swarm.keys.dir};
  // The operator's key certified again by the identity CA, expired since yesterday.
  ASSERT_EQ(
      run_command_line("openssl req -new -key " + ks.private_key("operator") +
                       " -subj '/O=deformguide/CN=operator' | openssl x509 -req -CA " + ks.identity_ca() + " -CAkey " +
                       ks.identity_ca_key() + " -set_serial 77 -days -1 -out " + ks.certificate("operator"))
          .code,
      0);
  dds::Participant recorder(swarm.as("recorder"));
  auto events = recorder.reader(dds::topic::SwarmEvent, [](const msg::SwarmEvent&) {});
  // Fast DDS refuses the participant at its start; a peer that skipped that check would fail the
  // handshake, where the reader verifies the certificate against the same CA.
  EXPECT_EQ(peer({"event"}, swarm.keys.dir, "operator").code, 3);
  EXPECT_EQ(heard(events), 0u);
}

TEST(SecureDds, RevokedDroneIsRefusedByParticipantsWithTheCrl) {
  Swarm swarm("revoked", 16);
  swarm.keys.enroll("--role drone --id 5");
  // What the drone keeps after its revocation: its key, certificate and permissions, and no CRL.
  TempKeystore kept("kept");
  std::filesystem::remove_all(kept.dir);
  std::filesystem::copy(swarm.keys.dir, kept.dir, std::filesystem::copy_options::recursive);
  {
    dds::Participant recorder(swarm.as("recorder"));
    auto plans = recorder.reader(dds::topic::AgentTrajectory, [](const msg::AgentTrajectory&) {});
    EXPECT_EQ(peer({"trajectory", "5"}, kept.dir, "drone-5").code, 0);
    EXPECT_GT(heard(plans), 0u) << "drone 5 was not heard before its revocation";
  }
  ASSERT_EQ(dg_keys("revoke " + swarm.keys.dir + " drone-5").code, 0);
  dds::Participant recorder(swarm.as("recorder"));  // participants load the CRL as they start
  auto plans = recorder.reader(dds::topic::AgentTrajectory, [](const msg::AgentTrajectory&) {});
  EXPECT_EQ(peer({"trajectory", "5"}, kept.dir, "drone-5").code, 0);
  EXPECT_EQ(heard(plans), 0u);
}

// Fast DDS's own log goes to stderr: `dg-ctl echo`'s stdout is a stream of samples for a program
// to parse, and Fast DDS printed its errors there. A recorder holding the operator's permissions is
// refused by Fast DDS at its start, which it logs as errors.
TEST(SecureDds, FastDdsErrorsGoToStderrAndLeaveStdoutToTheSamples) {
  Swarm swarm("log-route", 17);
  swarm.keys.enroll("--role operator");
  const security::Keystore ks{swarm.keys.dir};
  std::filesystem::copy_file(ks.permissions("operator"), ks.permissions("recorder"),
                             std::filesystem::copy_options::overwrite_existing);
  const std::string out = swarm.keys.dir + "/echo.out", err = swarm.keys.dir + "/echo.err";
  const auto r =
      run_command_line("(DG_KEYSTORE=" + swarm.keys.dir + " DG_IDENTITY=recorder timeout 20 " +
                       std::string(DG_BIN_DIR) + "/dg-ctl echo dg/swarm/event --count 1 > " + out + " 2> " + err + ")");
  EXPECT_NE(r.code, 0);
  EXPECT_EQ(slurp(out), "");
  EXPECT_NE(slurp(err).find("[fastdds] [error]"), std::string::npos) << slurp(err);
}

}  // namespace
}  // namespace dg::test
