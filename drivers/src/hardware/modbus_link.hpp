#pragma once
// One libmodbus connection (TCP or RTU) with the retry rules of modbus.hpp. Not thread safe: the
// Driver base serialises every call of the devices that share a link.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "spg/drivers/modbus.hpp"

struct _modbus;  // NOLINT(bugprone-reserved-identifier): libmodbus's own name (modbus_t)

namespace spg::drivers {

class ModbusLink {
 public:
  explicit ModbusLink(ModbusEndpoint endpoint);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  /// Connects unless connected: "DEVICE_UNREACHABLE" naming the endpoint.
  Status connect();
  void disconnect();
  bool connected() const { return connected_; }
  const ModbusEndpoint& endpoint() const { return endpoint_; }

  Status read(int unit, RegisterTable table, int address, int count, uint16_t* out);
  Status write(int unit, int address, const std::vector<uint16_t>& regs);
  Status write_coil(int unit, int address, bool on);

 private:
  /// Runs op (returns libmodbus's rc) with the retries; `what` names it in the detail.
  Status transact(const std::string& what, int unit, const std::function<int(_modbus*)>& op);

  ModbusEndpoint endpoint_;
  _modbus* ctx_ = nullptr;
  bool connected_ = false;
};

/// Links by endpoint link key, so that devices on one bus or server share a connection.
class ModbusLinkPool {
 public:
  std::shared_ptr<ModbusLink> get(const ModbusEndpoint& endpoint);

 private:
  std::map<std::string, std::shared_ptr<ModbusLink>> links_;
};

std::unique_ptr<RegulatorDevice> make_modbus_regulator(std::string name,
                                                       std::shared_ptr<ModbusLink> link,
                                                       const RegulatorMap& map, int unit_id);
std::unique_ptr<RigDevice> make_modbus_rig(std::shared_ptr<ModbusLink> link, const RigMap& map,
                                           int unit_id);

}  // namespace spg::drivers
