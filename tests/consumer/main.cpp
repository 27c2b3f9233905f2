// Uses the installed client library the way an application does: its error formatting on a
// status as spgd sends it, and a real call to a loopback port that refuses connections.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "spg/client/client.hpp"

namespace {

int failures = 0;

void expect_eq(const std::string& what, const std::string& got, const std::string& want) {
  const bool ok = got == want;
  std::printf("%s %s: \"%s\"%s\n", ok ? "ok  " : "FAIL", what.c_str(), got.c_str(),
              ok ? "" : (" (want \"" + want + "\")").c_str());
  if (!ok) ++failures;
}

/// A loopback TCP port bound but not listening: connecting to it is refused while it is held.
struct RefusingPort {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  int port = 0;
  RefusingPort() {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof addr;
    if (fd >= 0 && bind(fd, reinterpret_cast<sockaddr*>(&addr), len) == 0 &&
        getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
      port = ntohs(addr.sin_port);
    }
  }
  ~RefusingPort() {
    if (fd >= 0) close(fd);
  }
  RefusingPort(const RefusingPort&) = delete;
  RefusingPort& operator=(const RefusingPort&) = delete;
};

}  // namespace

int main() {
  using spg::client::RpcError;
  expect_eq("status_code_name", spg::client::status_code_name(grpc::StatusCode::OUT_OF_RANGE),
            "OUT_OF_RANGE");

  spg::v1::ErrorDetail detail;
  detail.set_field("target_force_n");
  const RpcError error(grpc::StatusCode::OUT_OF_RANGE, "[TARGET_UNREACHABLE] 9 N is beyond 4 N",
                       detail);
  expect_eq("describe", spg::client::describe(error),
            "OUT_OF_RANGE: TARGET_UNREACHABLE: 9 N is beyond 4 N (field target_force_n)");

  const RefusingPort refusing;
  if (refusing.port == 0) {
    std::printf("FAIL no loopback port to refuse connections\n");
    return 1;
  }
  spg::client::ClientOptions options;
  options.address = "127.0.0.1:" + std::to_string(refusing.port);
  options.timeout = std::chrono::seconds(10);
  const spg::client::Client client(options);
  try {
    const auto info = client.get_info();
    std::printf("FAIL GetInfo on %s returned: %s\n", options.address.c_str(),
                info.ShortDebugString().c_str());
    ++failures;
  } catch (const RpcError& e) {
    expect_eq("GetInfo on a refusing port", e.code_name(), "UNAVAILABLE");
  }
  return failures == 0 ? 0 : 1;
}
