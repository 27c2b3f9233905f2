#pragma once
// The sockets a process owns, read from /proc (no privileges needed for our own children): the
// inodes of /proc/<pid>/fd/* that are "socket:[N]", matched with /proc/<pid>/net/{udp,tcp}{,6}.
#include <sys/types.h>

#include <string>
#include <vector>

namespace spg::ddstest {

struct BoundSocket {
  std::string proto;    ///< "udp", "udp6", "tcp", "tcp6"
  std::string address;  ///< local address, "0.0.0.0", "127.0.0.1", "::"; v4-mapped as IPv4
  int port = 0;
  bool listening = false;  ///< TCP state LISTEN (always false for UDP)
};

/// Every UDP and TCP socket of `pid` with its local address. Throws std::runtime_error if /proc
/// cannot be read.
std::vector<BoundSocket> sockets_of(pid_t pid);
/// "udp 0.0.0.0:7410, tcp 127.0.0.1:4321 (listen), ..." for test output.
std::string describe(const std::vector<BoundSocket>& sockets);

}  // namespace spg::ddstest
