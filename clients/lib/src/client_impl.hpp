#pragma once
// What the client's source files share: the channel and stub, and a failed status as RpcError.
#include <grpcpp/grpcpp.h>

#include <memory>

#include "spg/client/client.hpp"
#include "spg/v1/gripper.grpc.pb.h"

namespace spg::client {

struct Client::Impl {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Gripper::Stub> stub;
};

/// The RpcError of a call that did not return OK (code, message, both trailers).
RpcError error_of(const grpc::Status& status, const grpc::ClientContext& context);

}  // namespace spg::client
