#include "modbus_test_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <string>

namespace spg::test {

ModbusTestServer::ModbusTestServer(int port) {
  ctx_ = modbus_new_tcp("127.0.0.1", port);
  map_ = modbus_mapping_new(200, 0, 200, 200);
  if (ctx_ == nullptr || map_ == nullptr) throw std::runtime_error("modbus server: no memory");
  listen_fd_ = modbus_tcp_listen(ctx_, 1);
  if (listen_fd_ < 0) {
    throw std::runtime_error(std::string("modbus server: listen: ") + modbus_strerror(errno));
  }
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  thread_ = std::thread([this] { run(); });
}

ModbusTestServer::~ModbusTestServer() {
  stop_ = true;
  thread_.join();
  if (client_fd_ >= 0) close(client_fd_);
  close(listen_fd_);
  modbus_mapping_free(map_);
  modbus_free(ctx_);
}

void ModbusTestServer::with_map(const std::function<void(modbus_mapping_t&)>& fn) {
  std::lock_guard<std::mutex> lock(m_);
  fn(*map_);
}

void ModbusTestServer::set_hook(std::function<ModbusAction(const ModbusRequest&)> hook) {
  std::lock_guard<std::mutex> lock(m_);
  hook_ = std::move(hook);
}

void ModbusTestServer::set_after(
    std::function<void(const ModbusRequest&, modbus_mapping_t&)> after) {
  std::lock_guard<std::mutex> lock(m_);
  after_ = std::move(after);
}

bool ModbusTestServer::wait_handled(int n) const {
  for (int i = 0; i < 1000 && handled_.load() < n; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return handled_.load() >= n;
}

void ModbusTestServer::drop_client() { drop_ = true; }

void ModbusTestServer::run() {
  uint8_t query[MODBUS_TCP_MAX_ADU_LENGTH];
  while (!stop_) {
    if (drop_.exchange(false) && client_fd_ >= 0) {
      close(client_fd_);
      client_fd_ = -1;
    }
    fd_set set;
    FD_ZERO(&set);
    FD_SET(listen_fd_, &set);
    if (client_fd_ >= 0) FD_SET(client_fd_, &set);
    timeval tv{0, 20000};
    if (select(std::max(listen_fd_, client_fd_) + 1, &set, nullptr, nullptr, &tv) <= 0) continue;
    if (FD_ISSET(listen_fd_, &set)) {
      const int fd = accept(listen_fd_, nullptr, nullptr);
      if (fd >= 0) {
        if (client_fd_ >= 0) close(client_fd_);
        client_fd_ = fd;
      }
      continue;
    }
    modbus_set_socket(ctx_, client_fd_);
    const int rc = modbus_receive(ctx_, query);
    if (rc <= 0) {  // closed by the client, or garbage
      if (rc < 0) {
        close(client_fd_);
        client_fd_ = -1;
      }
      continue;
    }
    ++requests_;
    ModbusRequest req;
    req.unit = query[6];
    req.function = query[7];
    req.address = (query[8] << 8) | query[9];
    std::unique_lock<std::mutex> lock(m_);
    const ModbusAction act = hook_ ? hook_(req) : ModbusAction{};
    lock.unlock();
    if (act.delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(act.delay_ms));
    if (act.drop) {
      close(client_fd_);
      client_fd_ = -1;
    } else if (!act.silent) {
      lock.lock();
      if (act.exception != 0) {
        modbus_reply_exception(ctx_, query, static_cast<unsigned>(act.exception));
      } else {
        modbus_reply(ctx_, query, rc, map_);
        if (after_) after_(req, *map_);
      }
      lock.unlock();
    }
    ++handled_;
  }
}

}  // namespace spg::test
