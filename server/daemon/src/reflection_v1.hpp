#pragma once
// grpc.reflection.v1.ServerReflection over the generated descriptor pool. Debian 12's gRPC 1.51
// ships only the v1alpha service (grpc++_reflection, which spgd also serves); v1 has the same
// messages in another package, and current tools (grpcurl, Postman) ask for it first.
#include <string>
#include <vector>

#include "grpc/reflection/v1/reflection.grpc.pb.h"

namespace spg::server {

class ReflectionV1 final : public grpc::reflection::v1::ServerReflection::Service {
 public:
  /// `services`: the full names list_services answers (the server's registered services).
  explicit ReflectionV1(std::vector<std::string> services) : services_(std::move(services)) {}

  grpc::Status ServerReflectionInfo(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<grpc::reflection::v1::ServerReflectionResponse,
                               grpc::reflection::v1::ServerReflectionRequest>* stream) override;

 private:
  std::vector<std::string> services_;
};

}  // namespace spg::server
