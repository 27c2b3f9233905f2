// The libmodbus connection and its retry rules (modbus.hpp).
#include "hardware/modbus_link.hpp"

#include <modbus.h>

#include <cerrno>
#include <string>

namespace spg::drivers {

std::string ModbusEndpoint::link_key() const {
  return transport == ModbusTransport::kTcp ? "tcp:" + host + ":" + std::to_string(port)
                                            : "rtu:" + device;
}

std::string ModbusEndpoint::describe() const {
  if (transport == ModbusTransport::kTcp) {
    return "modbus tcp " + host + ":" + std::to_string(port) + " unit " + std::to_string(unit_id);
  }
  return "modbus rtu " + device + " " + std::to_string(baud) + " " + std::string(1, parity) +
         std::to_string(data_bits) + std::to_string(stop_bits) + " unit " + std::to_string(unit_id);
}

ModbusLink::ModbusLink(ModbusEndpoint endpoint) : endpoint_(std::move(endpoint)) {}

ModbusLink::~ModbusLink() {
  disconnect();
  if (ctx_ != nullptr) {
    modbus_free(ctx_);
  }
}

Status ModbusLink::connect() {
  if (connected_) {
    return Status::success();
  }
  const ModbusEndpoint& e = endpoint_;
  if (ctx_ == nullptr) {
    ctx_ = e.transport == ModbusTransport::kTcp
               ? modbus_new_tcp_pi(e.host.c_str(), std::to_string(e.port).c_str())
               : modbus_new_rtu(e.device.c_str(), e.baud, e.parity, e.data_bits, e.stop_bits);
    if (ctx_ == nullptr) {
      return Status::failure("DEVICE_UNREACHABLE", e.describe() + ": cannot create the context: " +
                                                       modbus_strerror(errno));
    }
    const int ms = e.timeout_ms;
    modbus_set_response_timeout(ctx_, static_cast<uint32_t>(ms / 1000),
                                static_cast<uint32_t>((ms % 1000) * 1000));
  }
  if (modbus_connect(ctx_) != 0) {
    return Status::failure("DEVICE_UNREACHABLE",
                           e.describe() + ": cannot connect: " + modbus_strerror(errno));
  }
  connected_ = true;
  return Status::success();
}

void ModbusLink::disconnect() {
  if (ctx_ != nullptr && connected_) {
    modbus_close(ctx_);
  }
  connected_ = false;
}

namespace {
bool is_exception(int err) { return err >= EMBXILFUN && err <= EMBXGTAR; }
/// Exceptions a second attempt can cure (the device was busy or briefly failing).
bool retryable_exception(int err) { return err == EMBXSFAIL || err == EMBXACK || err == EMBXSBUSY; }
}  // namespace

Status ModbusLink::transact(const std::string& what, int unit,
                            const std::function<int(modbus_t*)>& op) {
  std::string last;
  bool refused = false;  ///< the last attempt got an exception response (the device is there)
  const int attempts = 1 + std::max(0, endpoint_.retries);
  for (int attempt = 0; attempt < attempts; ++attempt) {
    if (Status c = connect(); !c.ok) {
      last = c.detail.substr(endpoint_.describe().size() + 2);  // the endpoint is named below
      refused = false;
      continue;
    }
    modbus_set_slave(ctx_, unit);
    if (op(ctx_) >= 0) {
      return Status::success();
    }
    const int err = errno;
    last = modbus_strerror(err);
    refused = is_exception(err);
    if (refused) {
      if (!retryable_exception(err)) {
        return Status::failure("DEVICE_EXCEPTION", endpoint_.describe() + ": " + what +
                                                       ": exception response: " + last);
      }
      continue;
    }
    // No (valid) answer: a late reply must not be taken for the next request's.
    if (endpoint_.transport == ModbusTransport::kTcp) {
      disconnect();
    } else {
      modbus_flush(ctx_);
    }
  }
  return Status::failure(refused ? "DEVICE_EXCEPTION" : "DEVICE_LOST",
                         endpoint_.describe() + ": " + what + ": " + last + " (after " +
                             std::to_string(attempts) + " attempts)");
}

Status ModbusLink::read(int unit, RegisterTable table, int address, int count, uint16_t* out) {
  const bool input = table == RegisterTable::kInput;
  const std::string what = std::string(input ? "read input register " : "read holding register ") +
                           std::to_string(address);
  return transact(what, unit, [&](modbus_t* ctx) {
    const int rc = input ? modbus_read_input_registers(ctx, address, count, out)
                         : modbus_read_registers(ctx, address, count, out);
    if (rc >= 0 && rc != count) {
      errno = EMBMDATA;
      return -1;
    }
    return rc;
  });
}

Status ModbusLink::write(int unit, int address, const std::vector<uint16_t>& regs) {
  return transact("write register " + std::to_string(address), unit, [&](modbus_t* ctx) {
    // One register: function 6 (every device has it); two: function 16.
    return regs.size() == 1
               ? modbus_write_register(ctx, address, regs[0])
               : modbus_write_registers(ctx, address, static_cast<int>(regs.size()), regs.data());
  });
}

Status ModbusLink::write_coil(int unit, int address, bool on) {
  return transact("write coil " + std::to_string(address), unit,
                  [&](modbus_t* ctx) { return modbus_write_bit(ctx, address, on ? 1 : 0); });
}

std::shared_ptr<ModbusLink> ModbusLinkPool::get(const ModbusEndpoint& endpoint) {
  auto& link = links_[endpoint.link_key()];
  if (!link) {
    link = std::make_shared<ModbusLink>(endpoint);
  }
  return link;
}

}  // namespace spg::drivers
