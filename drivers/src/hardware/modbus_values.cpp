// Register values <-> physical values (modbus.hpp).
#include <cmath>
#include <cstring>
#include <sstream>

#include "spg/drivers/modbus.hpp"

namespace spg::drivers {

Result<std::vector<uint16_t>> encode_value(const RegisterValue& map, double value) {
  using R = Result<std::vector<uint16_t>>;
  const double raw = (value - map.offset) / map.scale;
  if (map.type == ValueType::kFloat32) {
    const auto f = static_cast<float>(raw);
    if (!std::isfinite(f)) {
      return R::failure(Status::failure("VALUE_NOT_REPRESENTABLE", "not a finite float32"));
    }
    uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    const auto hi = static_cast<uint16_t>(bits >> 16);
    const auto lo = static_cast<uint16_t>(bits & 0xFFFFu);
    return R::success(map.word_order == WordOrder::kHighFirst ? std::vector<uint16_t>{hi, lo}
                                                              : std::vector<uint16_t>{lo, hi});
  }
  const double r = std::round(raw);
  const double lo = map.type == ValueType::kInt16 ? -32768.0 : 0.0;
  const double hi = map.type == ValueType::kInt16 ? 32767.0 : 65535.0;
  if (!(r >= lo && r <= hi)) {
    std::ostringstream s;
    s << value << " is raw " << r << ", outside the register's [" << lo << ", " << hi << "]";
    return R::failure(Status::failure("VALUE_NOT_REPRESENTABLE", s.str()));
  }
  const auto v = static_cast<int32_t>(r);
  return R::success({static_cast<uint16_t>(v & 0xFFFF)});
}

double decode_value(const RegisterValue& map, const uint16_t* regs) {
  double raw = 0.0;
  if (map.type == ValueType::kFloat32) {
    const bool high_first = map.word_order == WordOrder::kHighFirst;
    const uint32_t hi = high_first ? regs[0] : regs[1];
    const uint32_t lo = high_first ? regs[1] : regs[0];
    const uint32_t bits = (hi << 16) | lo;
    float f = 0.0f;
    std::memcpy(&f, &bits, sizeof f);
    raw = f;
  } else if (map.type == ValueType::kInt16) {
    raw = static_cast<int16_t>(regs[0]);
  } else {
    raw = regs[0];
  }
  return raw * map.scale + map.offset;
}

}  // namespace spg::drivers
