// The wire of a secured swarm, as anyone on its network would record it: an operator's JOIN to a
// recorder over UDP on the loopback of a network namespace the test makes, captured with tcpdump.
// In plain mode the capture holds the event's reason; secured, the same sample is delivered and no
// byte of it is in the capture, though the capture is full of RTPS traffic.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "support/child.hpp"
#include "support/command.hpp"
#include "temp_keystore.hpp"

namespace dg::test {
namespace {

constexpr const char* kCanary = "capture-canary-5e1d";  // the JOIN's reason: bytes nothing else holds

// A network namespace of the test's own, its loopback up; deleted at the end, also on failure.
struct Namespace {
  Namespace() : name("dg-capture-" + std::to_string(getpid())) {
    run_command_line("ip netns del " + name);
    const auto r = run_command_line("ip netns add " + name + " && ip -n " + name + " link set lo up");
    EXPECT_EQ(r.code, 0) << r.printed;
  }
  ~Namespace() { run_command_line("ip netns del " + name); }
  std::string name;
};

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::size_t count(const std::string& bytes, const std::string& what) {
  std::size_t n = 0;
  for (auto at = bytes.find(what); at != std::string::npos; at = bytes.find(what, at + 1)) ++n;
  return n;
}

struct Capture {
  std::string pcap;     // the captured bytes
  std::string echoed;   // what the recorder printed
  std::string printed;  // the script's own output: exit codes
};

// One JOIN from an operator to a recorder (dg-ctl echo) over UDP only (profile lan: no shared
// memory, which a capture would not see), captured on the namespace's loopback; secured when
// `keystore` is given. Every process is the script's child and ends, or is ended, by its PID.
Capture capture(const Namespace& ns, const std::string& keystore, const std::filesystem::path& dir) {
  const std::string bin = DG_BIN_DIR, pcap = (dir / "wire.pcap").string(), echo = (dir / "echo.jsonl").string(),
                    tcpdump_log = (dir / "tcpdump.log").string();
  const auto as = [&](const std::string& identity) {
    return keystore.empty() ? std::string("env -u DG_KEYSTORE -u DG_IDENTITY ")
                            : "env DG_KEYSTORE=" + keystore + " DG_IDENTITY=" + identity + " ";
  };
  const std::string script =
      // -Z root: tcpdump would otherwise write as its own user, into the test's folder; immediate
      // mode: else the packets still in the kernel's buffer at the SIGINT are lost.
      "tcpdump -Z root --immediate-mode -i lo -U -n -w " + pcap + " udp 2>" + tcpdump_log + " & tp=$!; " +
      "for i in $(seq 100); do grep -q listening " + tcpdump_log + " && break; sleep 0.05; done; " + as("recorder") +
      "DG_PROFILE=lan " + bin + "/dg-ctl echo dg/swarm/event --count 1 --timeout 30 >" + echo + " & ep=$!; " +
      as("operator") + "DG_PROFILE=lan " + bin + "/dg-ctl --wait 30 join --id 7 --at 1,2,1.5 --reason " + kCanary +
      " >/dev/null 2>&1; jc=$?; wait $ep; ec=$?; sleep 0.5; kill -INT $tp; wait $tp; echo join=$jc echo=$ec tcpdump=$?";
  const auto r = run_command_line("ip netns exec " + ns.name + " sh -c '" + script + "'");
  return {slurp(pcap), slurp(echo), r.printed};
}

}  // namespace

TEST(SecureWire, NoByteOfTheSampleIsInALoopbackCaptureOfASecuredMissionAndItIsInAPlainOne) {
  if (geteuid() != 0) GTEST_SKIP() << "a network namespace needs root";
  ASSERT_EQ(run_command_line("command -v tcpdump").code, 0) << "tcpdump is missing: deploy/dg setup installs it";
  private_domain(171);
  const Namespace ns;
  TempKeystore keys("capture");
  ASSERT_EQ(dg_keys("governance " + keys.dir).code, 0);
  keys.enroll("--role operator");
  keys.enroll("--role recorder");
  const std::filesystem::path dir =
      std::filesystem::path(keys.dir).parent_path() / ("dg-capture-" + std::to_string(getpid()));
  for (const bool secured : {false, true}) {
    SCOPED_TRACE(secured ? "secured" : "plain");
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const Capture c = capture(ns, secured ? keys.dir : "", dir);
    EXPECT_NE(c.printed.find("join=0 echo=0 tcpdump=0"), std::string::npos) << c.printed;
    EXPECT_NE(c.echoed.find(kCanary), std::string::npos) << "the recorder got the JOIN: " << c.echoed;
    EXPECT_GT(count(c.pcap, "RTPS"), 10u) << "the capture holds the participants' traffic";
    if (secured)
      EXPECT_EQ(count(c.pcap, kCanary), 0u) << "the JOIN's reason is on the wire in clear";
    else
      EXPECT_GT(count(c.pcap, kCanary), 0u) << "a plain JOIN's reason is on the wire";
  }
  std::filesystem::remove_all(dir);
}

}  // namespace dg::test
