#pragma once
// Adapter from the domain's EventSink seam to the DDS telemetry publisher.
#include <memory>

#include "spg/access/lease.hpp"
#include "spg/domain/controller.hpp"
#include "spg/telemetry/telemetry.hpp"

namespace spg::server {

/// Forwards operation events and profiles to a Publisher; never throws.
class TelemetrySink final : public domain::EventSink {
 public:
  explicit TelemetrySink(telemetry::Publisher& publisher) : pub_(publisher) {}
  void operation(domain::OpEvent kind, const std::string& operation_id, const std::string& name,
                 const std::string& peer, std::uint32_t step, std::uint32_t step_count,
                 const std::string& reason) noexcept override;
  void profile(const StiffnessProfile& profile, const std::string& profile_id,
               const std::string& label) noexcept override;

 private:
  telemetry::Publisher& pub_;
};

/// The state sample the publisher polls, from the controller's state and the lease (null:
/// leases disabled). The lease is read through LeaseManager::snapshot(), which takes none of the
/// locks of the RPC path.
telemetry::StateSample state_sample(const domain::Controller& controller,
                                    const access::LeaseManager* leases) noexcept;

}  // namespace spg::server
