#pragma once
// The input format of fuzz_requests, shared by the target, its replay and the seed generator
// (make_corpus.cpp): byte 0 = index of the RPC in the service descriptor (modulo the method
// count), byte 1 = access mode (the bits below), then the serialized request.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "spg/v1/gripper.pb.h"

namespace spg::fuzz_requests {

/// Access mode bits (byte 1). Without kLeases: open access, no lease manager (LEASES_DISABLED).
inline constexpr std::uint8_t kLeases = 1;     ///< leases enabled (a 5 s lease on a fixed clock)
inline constexpr std::uint8_t kHoldLease = 2;  ///< the caller holds a lease and sends `spg-lease`
inline constexpr std::uint8_t kExpire = 4;     ///< that lease has expired
/// A request's `lease_id` with this value becomes the held lease's id (kHoldLease).
inline constexpr char kHeldLeasePlaceholder[] = "@held";

/// spg.v1.Gripper, from gripper.proto's file descriptor (which any of its messages loads).
inline const google::protobuf::ServiceDescriptor* gripper_service() {
  return v1::FitSPAModelRequest::descriptor()->file()->FindServiceByName("Gripper");
}

/// Per RPC (descriptor order): inputs that picked it, and those answered OK (the replay's report).
struct RpcTally {
  std::size_t inputs = 0;
  std::size_t ok = 0;
};
const std::vector<RpcTally>& rpc_tallies();

}  // namespace spg::fuzz_requests
