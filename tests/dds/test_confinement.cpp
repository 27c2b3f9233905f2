// Network confinement of a real spgd (issue 12, docs/security-dds.md "Binding"): the sockets it
// binds, read from /proc by its pid, and a second daemon on a taken gRPC port.
#include <set>

#include "daemon_scenario.hpp"
#include "sockets.hpp"

namespace spg::ddstest {
namespace {

class Confinement : public DaemonScenario {};

int port_of(const std::string& address) {
  return std::stoi(address.substr(address.rfind(':') + 1));
}

TEST_F(Confinement, SocketsAreLoopbackExceptCycloneUnicastReceive) {
  std::string address;
  Process spgd = start_daemon("spgd", daemon_yaml("spg-sockets"), &address);
  ASSERT_NE(address, "") << log_of("spgd");
  // Telemetry is up once a subscriber matched: its sockets exist by then.
  Process sub = spawn({client(), "--config", config_.string(), "--count", "1"}, "sub");
  EXPECT_TRUE(sub.wait(seconds(60)).ok()) << log_of("sub");
  const auto sockets = sockets_of(spgd.pid());
  std::printf("  spgd pid %d sockets: %s\n", static_cast<int>(spgd.pid()),
              describe(sockets).c_str());

  std::vector<BoundSocket> listeners;
  std::set<std::string> udp_addresses;
  for (const auto& s : sockets) {
    if (s.listening) listeners.push_back(s);
    if (s.proto.rfind("udp", 0) == 0) udp_addresses.insert(s.address);
  }
  // gRPC: one listener, the reported one (with SO_REUSEPORT gRPC 1.51 had a second one on
  // another port for "127.0.0.1:0"). It is an IPv6 socket bound to ::ffff:127.0.0.1.
  ASSERT_EQ(listeners.size(), 1u) << describe(sockets);
  EXPECT_EQ(listeners[0].address, "127.0.0.1");
  EXPECT_EQ(listeners[0].port, port_of(address));
  // Cyclone 0.10: transmit sockets on the configured 127.0.0.1, unicast receive sockets on ANY
  // (ddsi_udp.c hard-codes INADDR_ANY for them; no option): nothing on another address.
  EXPECT_EQ(udp_addresses, (std::set<std::string>{"0.0.0.0", "127.0.0.1"}))
      << "Cyclone's binding changed: update docs/security-dds.md. " << describe(sockets);
  EXPECT_TRUE(spgd.stop(seconds(60)).ok());
}

TEST_F(Confinement, SecondDaemonOnTakenPortFailsClearly) {
  std::string first;
  Process a = start_daemon("a", daemon_yaml("spg-port-a"), &first);
  ASSERT_NE(first, "") << log_of("a");
  const std::string taken = "127.0.0.1:" + std::to_string(port_of(first));
  std::string second;
  Process b = start_daemon("b", daemon_yaml("spg-port-b", taken), &second);
  EXPECT_EQ(second, "") << "a second spgd serves on the taken port " << taken;
  const ExitStatus eb = b.wait(seconds(60));
  EXPECT_EQ(eb.exit_code(), 1) << eb.describe() << "\n" << log_of("b");
  EXPECT_NE(log_of("b").find("LISTEN_FAILED"), std::string::npos) << log_of("b");
  EXPECT_NE(log_of("b").find("cannot listen on " + taken), std::string::npos) << log_of("b");
  // The first one still owns its port and answers.
  std::string out;
  EXPECT_TRUE(spgctl_ok(first, {"info"}, "info", &out)) << out;
  EXPECT_NE(out.find("spg-port-a"), std::string::npos) << out;
  EXPECT_TRUE(a.stop(seconds(60)).ok());
}

}  // namespace
}  // namespace spg::ddstest
