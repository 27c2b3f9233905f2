#include "sockets.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace spg::ddstest {
namespace {

std::set<unsigned long> socket_inodes(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid) + "/fd";
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) throw std::runtime_error("cannot list " + dir);
  std::set<unsigned long> out;
  while (const dirent* e = readdir(d)) {
    char target[128] = {0};
    const std::string link = dir + "/" + e->d_name;
    const ssize_t n = readlink(link.c_str(), target, sizeof target - 1);
    unsigned long inode = 0;
    if (n > 0 && std::sscanf(target, "socket:[%lu]", &inode) == 1) out.insert(inode);
  }
  closedir(d);
  return out;
}

/// "0100007F" (IPv4, host order bytes as the kernel prints them) or 32 hex digits (IPv6).
std::string address_of(const std::string& hex) {
  char text[INET6_ADDRSTRLEN] = {0};
  if (hex.size() == 8) {
    in_addr a{};
    a.s_addr = static_cast<in_addr_t>(std::stoul(hex, nullptr, 16));
    inet_ntop(AF_INET, &a, text, sizeof text);
  } else {
    in6_addr a{};
    for (int w = 0; w < 4; ++w) {
      const auto word = static_cast<uint32_t>(
          std::stoul(hex.substr(static_cast<std::size_t>(w) * 8, 8), nullptr, 16));
      std::memcpy(&a.s6_addr[static_cast<std::size_t>(w) * 4], &word, 4);
    }
    inet_ntop(AF_INET6, &a, text, sizeof text);
  }
  // gRPC listens on an IPv6 socket bound to the v4-mapped "::ffff:127.0.0.1": report 127.0.0.1.
  const std::string s = text;
  const std::string mapped = "::ffff:";
  if (s.rfind(mapped, 0) == 0 && s.find('.') != std::string::npos) return s.substr(mapped.size());
  return s;
}

}  // namespace

std::vector<BoundSocket> sockets_of(pid_t pid) {
  const std::set<unsigned long> inodes = socket_inodes(pid);
  std::vector<BoundSocket> out;
  for (const std::string proto : {"udp", "udp6", "tcp", "tcp6"}) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/net/" + proto);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream f(line);
      std::string slot, local, remote, state, queues, timer, retr, uid, timeout;
      unsigned long inode = 0;
      f >> slot >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
      if (!f || inodes.count(inode) == 0) continue;
      const auto colon = local.find(':');
      BoundSocket s;
      s.proto = proto;
      s.address = address_of(local.substr(0, colon));
      s.port = static_cast<int>(std::stoul(local.substr(colon + 1), nullptr, 16));
      s.listening = proto.rfind("tcp", 0) == 0 && state == "0A";
      out.push_back(s);
    }
  }
  return out;
}

std::string describe(const std::vector<BoundSocket>& sockets) {
  std::string out;
  for (const auto& s : sockets) {
    if (!out.empty()) out += ", ";
    out +=
        s.proto + " " + s.address + ":" + std::to_string(s.port) + (s.listening ? " (listen)" : "");
  }
  return out.empty() ? "(none)" : out;
}

}  // namespace spg::ddstest
