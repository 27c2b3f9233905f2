#include "mjpeg_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace spg::test {

namespace {

constexpr char kBoundary[] = "spgframe";

std::runtime_error sys_error(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

/// Sends all of `data` (false once the client is gone or the server stops).
bool send_all(int fd, const void* data, std::size_t size, const std::atomic<bool>& stopping) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0 && !stopping.load()) {
    pollfd w{fd, POLLOUT, 0};
    const int r = ::poll(&w, 1, 100);
    if (r < 0 && errno != EINTR) {
      return false;
    }
    if (r <= 0) {
      continue;
    }
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) {
      continue;
    }
    if (n <= 0) {
      return false;
    }
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return size == 0;
}

/// Reads the request up to its blank line (bounded); false if the client went away first.
bool read_request(int fd, const std::atomic<bool>& stopping) {
  std::string req;
  char buf[1024];
  while (req.find("\r\n\r\n") == std::string::npos && req.size() < 16384 && !stopping.load()) {
    pollfd r{fd, POLLIN, 0};
    const int k = ::poll(&r, 1, 100);
    if (k < 0 && errno != EINTR) {
      return false;
    }
    if (k <= 0) {
      continue;
    }
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) {
      return false;
    }
    req.append(buf, static_cast<std::size_t>(n));
  }
  return req.find("\r\n\r\n") != std::string::npos;
}

}  // namespace

struct MjpegServer::Client {
  int fd = -1;
  std::atomic<bool> done{false};
  std::thread thread;
};

MjpegServer::MjpegServer(int port) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) {
    throw sys_error("socket");
  }
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(listen_fd_, 8) != 0) {
    const auto e = sys_error("bind/listen 127.0.0.1:" + std::to_string(port));
    ::close(listen_fd_);
    throw e;
  }
  socklen_t len = sizeof a;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  acceptor_ = std::thread([this] { accept_loop(); });
}

MjpegServer::~MjpegServer() { stop(); }

void MjpegServer::stop() {
  if (stopping_.exchange(true)) {
    return;
  }
  cv_.notify_all();
  if (acceptor_.joinable()) {
    acceptor_.join();
  }
  std::vector<std::unique_ptr<Client>> clients;
  {
    std::lock_guard<std::mutex> lock(m_);
    clients.swap(clients_);
  }
  for (auto& c : clients) {
    if (c->thread.joinable()) {
      c->thread.join();
    }
    ::close(c->fd);
  }
  ::close(listen_fd_);
}

void MjpegServer::publish(std::vector<unsigned char> jpeg) {
  {
    std::lock_guard<std::mutex> lock(m_);
    frame_ = std::make_shared<const std::vector<unsigned char>>(std::move(jpeg));
    ++seq_;
  }
  cv_.notify_all();
}

void MjpegServer::set_paused(bool paused) {
  paused_ = paused;
  cv_.notify_all();
}

void MjpegServer::accept_loop() {
  while (!stopping_.load()) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) {
      continue;
    }
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) {
      continue;
    }
    // A small send buffer: frames wait in the server (and are replaced by newer ones), not in
    // the kernel.
    const int sndbuf = 64 * 1024;
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
    ++connections_;
    auto client = std::make_unique<Client>();
    client->fd = fd;
    Client& c = *client;
    std::lock_guard<std::mutex> lock(m_);
    // Finished clients are reaped here (bounded: one thread per live connection).
    for (auto it = clients_.begin(); it != clients_.end();) {
      if ((*it)->done.load()) {
        (*it)->thread.join();
        ::close((*it)->fd);
        it = clients_.erase(it);
      } else {
        ++it;
      }
    }
    c.thread = std::thread([this, &c] {
      serve(c);
      c.done = true;
    });
    clients_.push_back(std::move(client));
  }
}

void MjpegServer::serve(Client& c) {
  if (!read_request(c.fd, stopping_)) {
    return;
  }
  const std::string head = std::string("HTTP/1.0 200 OK\r\nServer: spg-camera-peer\r\n") +
                           "Cache-Control: no-cache\r\nConnection: close\r\n" +
                           "Content-Type: multipart/x-mixed-replace;boundary=" + kBoundary +
                           "\r\n\r\n";
  if (!send_all(c.fd, head.data(), head.size(), stopping_)) {
    return;
  }
  std::uint64_t last = 0;
  for (;;) {
    std::shared_ptr<const std::vector<unsigned char>> frame;
    {
      std::unique_lock<std::mutex> lock(m_);
      const bool fresh = cv_.wait_for(lock, std::chrono::milliseconds(100), [&] {
        return stopping_.load() || (!paused_.load() && frame_ && seq_ != last);
      });
      if (stopping_.load()) {
        return;
      }
      if (!fresh) {
        continue;
      }
      frame = frame_;
      last = seq_;
    }
    const std::string part =
        std::string("--") + kBoundary +
        "\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(frame->size()) +
        "\r\n\r\n";
    if (!send_all(c.fd, part.data(), part.size(), stopping_) ||
        !send_all(c.fd, frame->data(), frame->size(), stopping_) ||
        !send_all(c.fd, "\r\n", 2, stopping_)) {
      return;
    }
    ++sent_;
  }
}

}  // namespace spg::test
