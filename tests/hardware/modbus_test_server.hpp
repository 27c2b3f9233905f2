#pragma once
// Test-only: a Modbus TCP server built on libmodbus's own server API (modbus_tcp_listen,
// modbus_receive, modbus_reply), in a thread of the test, on 127.0.0.1 and a free port. One client
// at a time (a new connection replaces the old one). A hook decides per request: answer, answer
// with an exception, answer late, or drop the connection; another runs after every answer (the
// test's device physics).
#include <modbus.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

namespace spg::test {

struct ModbusRequest {
  int function = 0;  ///< 3 read holding, 4 read input, 5 write coil, 6/16 write register(s)
  int address = 0;
  int unit = 0;
};

struct ModbusAction {
  int exception = 0;    ///< MODBUS_EXCEPTION_* to answer with, 0: answer normally
  int delay_ms = 0;     ///< answer this late
  bool drop = false;    ///< close the connection instead of answering
  bool silent = false;  ///< never answer
};

class ModbusTestServer {
 public:
  /// Listens on 127.0.0.1 and `port` (0: a free one). Throws std::runtime_error.
  explicit ModbusTestServer(int port = 0);
  ~ModbusTestServer();
  ModbusTestServer(const ModbusTestServer&) = delete;
  ModbusTestServer& operator=(const ModbusTestServer&) = delete;

  int port() const { return port_; }
  /// Registers / coils (0..199 each), under the server's lock.
  void with_map(const std::function<void(modbus_mapping_t&)>& fn);
  void set_hook(std::function<ModbusAction(const ModbusRequest&)> hook);
  void set_after(std::function<void(const ModbusRequest&, modbus_mapping_t&)> after);
  int requests() const { return requests_.load(); }
  /// Waits (at most 5 s) until `n` requests were handled, late answers included.
  bool wait_handled(int n) const;
  /// Closes the current client connection (the device drops it).
  void drop_client();

 private:
  void run();
  modbus_t* ctx_ = nullptr;
  modbus_mapping_t* map_ = nullptr;
  int listen_fd_ = -1;
  int client_fd_ = -1;
  int port_ = 0;
  std::mutex m_;
  std::function<ModbusAction(const ModbusRequest&)> hook_;
  std::function<void(const ModbusRequest&, modbus_mapping_t&)> after_;
  std::atomic<int> requests_{0};
  std::atomic<int> handled_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> drop_{false};
  std::thread thread_;
};

}  // namespace spg::test
