// No participant created by the project's defaults sends to a non-loopback address. The
// publisher and the spy run with their defaults inside a fresh network namespace that has `lo`
// and a veth pair with an address and the default route; an nftables counter there
// counts every packet leaving by any interface other than `lo`. It must stay at 0, while
// the samples still flow, and every locator the publisher announces is loopback or SHM.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <string>

#include "dds_domain.hpp"
#include "subprocess.hpp"

namespace teleop::dds {
namespace {

using namespace std::chrono_literals;

// Runs a command to completion (bounded) and returns {exit code, stdout}.
std::pair<int, std::string> Run(std::vector<std::string> argv) {
  test::Subprocess process{std::move(argv)};
  const auto code = process.Wait(20s);
  return {code.value_or(-1), process.Out() + process.Err()};
}

class Namespace {
 public:
  explicit Namespace(const std::string& suffix = "")
      : name_{"teleop_dds_" + std::to_string(getpid()) + suffix} {
    ok_ = Run({"ip", "netns", "add", name_}).first == 0;
  }
  ~Namespace() {
    if (ok_) Run({"ip", "netns", "del", name_});
  }
  Namespace(const Namespace&) = delete;
  Namespace& operator=(const Namespace&) = delete;
  [[nodiscard]] bool Ok() const { return ok_; }
  [[nodiscard]] const std::string& Name() const { return name_; }
  // `argv` run inside the namespace.
  std::vector<std::string> In(std::vector<std::string> argv) const {
    argv.insert(argv.begin(), {"ip", "netns", "exec", name_});
    return argv;
  }
  void MustRun(std::vector<std::string> argv) const {
    const auto [code, out] = Run(In(argv));
    ASSERT_EQ(code, 0) << out;
  }

 private:
  std::string name_;
  bool ok_ = false;
};

std::uint64_t NonLoopbackPackets(const Namespace& ns) {
  const auto [code, out] = Run(ns.In({"nft", "-j", "list", "table", "inet", "teleop_probe"}));
  EXPECT_EQ(code, 0) << out;
  const auto json = nlohmann::json::parse(out, nullptr, false);
  for (const auto& item : json["nftables"]) {
    if (!item.contains("rule")) continue;
    for (const auto& expr : item["rule"]["expr"]) {
      if (expr.contains("counter")) return expr["counter"]["packets"].get<std::uint64_t>();
    }
  }
  ADD_FAILURE() << "no counter in " << out;
  return 0;
}

TEST(LoopbackOnly, DefaultParticipantsSendNothingOffLoopback) {
  const test::DdsDomain domain;
  if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns (network namespaces)";
  Namespace ns;
  if (!ns.Ok()) GTEST_SKIP() << "ip netns add failed: no network namespace support here";
  // This kernel has no dummy interfaces; a veth pair with both ends in the namespace serves
  // (whatever leaves by veth0 arrives at veth1, still inside).
  // The kernel's own IPv6 autoconfiguration (router solicitations, MLD) would be counted:
  // switch IPv6 off in the namespace, so every counted packet is somebody's choice.
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"sysctl", "-q", "-w", "net.ipv6.conf.all.disable_ipv6=1",
                                      "net.ipv6.conf.default.disable_ipv6=1"}));
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"ip", "link", "set", "lo", "up"}));
  ASSERT_NO_FATAL_FAILURE(
      ns.MustRun({"ip", "link", "add", "veth0", "type", "veth", "peer", "name", "veth1"}));
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"ip", "addr", "add", "10.213.7.1/24", "dev", "veth0"}));
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"ip", "link", "set", "veth1", "up"}));
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"ip", "link", "set", "veth0", "up", "multicast", "on"}));
  ASSERT_NO_FATAL_FAILURE(
      ns.MustRun({"ip", "route", "add", "default", "via", "10.213.7.2", "dev", "veth0"}));
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"ip", "route", "add", "224.0.0.0/4", "dev", "veth0"}));
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"nft", "add", "table", "inet", "teleop_probe"}));
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"nft", "add", "chain", "inet", "teleop_probe", "out",
                                      "{ type filter hook output priority 0; policy accept; }"}));
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"nft", "add", "rule", "inet", "teleop_probe", "out",
                                      "oifname", "!=", "lo", "counter"}));
  ASSERT_EQ(NonLoopbackPackets(ns), 0U);

  test::Subprocess publisher{ns.In({TELEOP_TEST_PUBLISHER, "--topic", "vehicle_state",
                                    "--domain", domain.Arg(), "--rate", "50"})};
  ASSERT_TRUE(publisher.WaitForOutput("ready", 10s)) << publisher.Err();
  {
    test::Subprocess echo{ns.In({TELEOP_SPY, "--domain", domain.Arg(), "echo", "vehicle_state",
                                 "--json", "--count", "20", "--timeout", "10"})};
    const auto code = echo.Wait(30s);
    ASSERT_EQ(code.value_or(-1), 0) << echo.Err();
  }
  {
    test::Subprocess spy{ns.In({TELEOP_SPY, "--domain", domain.Arg(), "participants", "--json"})};
    ASSERT_EQ(spy.Wait(30s).value_or(-1), 0) << spy.Err();
    const auto participants = nlohmann::json::parse(spy.Out());
    bool found = false;
    for (const auto& p : participants) {
      if (p["name"] != "teleop-test-publisher") continue;
      found = true;
      for (const auto& locator : p["locators"]) {
        const std::string text = locator.get<std::string>();
        EXPECT_TRUE(text.starts_with("SHM:") || text.starts_with("UDPv4:127.0.0.1:")) << text;
      }
    }
    EXPECT_TRUE(found) << spy.Out();
  }
  publisher.Kill();
  EXPECT_EQ(NonLoopbackPackets(ns), 0U) << "a default participant sent off loopback";

  // The probe itself works: one datagram to the dummy's subnet is counted.
  ASSERT_NO_FATAL_FAILURE(ns.MustRun({"bash", "-c", "echo probe > /dev/udp/10.213.7.2/9"}));
  EXPECT_GE(NonLoopbackPackets(ns), 1U) << "the counter does not see non-loopback packets";
}

// Two "hosts" (namespaces joined by a veth pair, UDP only: shared memory ignores namespaces)
// talk with the `lan` profile's transport, its interface and peers given on the command line
// (lan-insecure: the secured lan profile is tested in tests/system/security_test.sh).
TEST(LanProfile, TwoHostsTalkOverTheChosenInterface) {
  const test::DdsDomain domain;
  if (geteuid() != 0) GTEST_SKIP() << "needs root for ip netns (network namespaces)";
  Namespace vehicle{"_a"};
  Namespace simulator{"_b"};
  if (!vehicle.Ok() || !simulator.Ok()) GTEST_SKIP() << "ip netns add failed";
  for (const Namespace* ns : {&vehicle, &simulator}) {
    ASSERT_NO_FATAL_FAILURE(ns->MustRun({"sysctl", "-q", "-w",
                                         "net.ipv6.conf.all.disable_ipv6=1",
                                         "net.ipv6.conf.default.disable_ipv6=1"}));
    ASSERT_NO_FATAL_FAILURE(ns->MustRun({"ip", "link", "set", "lo", "up"}));
  }
  ASSERT_NO_FATAL_FAILURE(vehicle.MustRun({"ip", "link", "add", "va", "type", "veth", "peer",
                                           "name", "vb", "netns", simulator.Name()}));
  ASSERT_NO_FATAL_FAILURE(vehicle.MustRun({"ip", "addr", "add", "10.213.8.1/24", "dev", "va"}));
  ASSERT_NO_FATAL_FAILURE(vehicle.MustRun({"ip", "link", "set", "va", "up"}));
  ASSERT_NO_FATAL_FAILURE(
      simulator.MustRun({"ip", "addr", "add", "10.213.8.2/24", "dev", "vb"}));
  ASSERT_NO_FATAL_FAILURE(simulator.MustRun({"ip", "link", "set", "vb", "up"}));
  // A participant made before its interface is operationally up found no usable interface.
  const auto up = [](const Namespace& ns, const char* dev) {
    return dds::Run(ns.In({"cat", std::string{"/sys/class/net/"} + dev + "/operstate"}))
               .second.starts_with("up");
  };
  ASSERT_TRUE(test::WaitFor([&] { return up(vehicle, "va") && up(simulator, "vb"); }, 10s));

  test::Subprocess publisher{vehicle.In({TELEOP_TEST_PUBLISHER, "--topic", "vehicle_state",
                                         "--domain", domain.Arg(), "--rate", "50", "--profile", "lan-insecure",
                                         "--interface", "10.213.8.1", "--peer", "10.213.8.2"})};
  ASSERT_TRUE(publisher.WaitForOutput("ready", 10s)) << publisher.Err();
  test::Subprocess echo{simulator.In({TELEOP_SPY, "--domain", domain.Arg(), "--profile", "lan-insecure",
                                      "--interface", "10.213.8.2", "--peer", "10.213.8.1",
                                      "echo", "vehicle_state", "--json", "--count", "10",
                                      "--timeout", "15"})};
  ASSERT_EQ(echo.Wait(30s).value_or(-1), 0) << echo.Err();
  EXPECT_NE(echo.Out().find("\"speed_mps\":3.5"), std::string::npos) << echo.Out();
}

}  // namespace
}  // namespace teleop::dds
