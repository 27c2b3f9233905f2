#pragma once
// grpc.health.v1.Health, served on the sync server's threads. It replaces gRPC's default health
// service (EnableDefaultHealthCheckService), which in Debian's gRPC 1.51 is a callback service:
// its completion queue comes with two "nexting" threads that poll the server's connections too,
// so every call of every service was read by one thread and handed to a sync thread by another
// (docs/performance.md, "GetState throughput"). Same behaviour for clients: Check answers the
// status of a known service name ("" is the server) and NOT_FOUND for another; Watch sends the
// status (SERVICE_UNKNOWN for an unknown name) and every change until the call ends or the
// service shuts down.
#include <condition_variable>
#include <map>
#include <mutex>
#include <string>

#include "grpc/health/v1/health.grpc.pb.h"

namespace spg::server {

class HealthService final : public grpc::health::v1::Health::Service {
 public:
  using Response = grpc::health::v1::HealthCheckResponse;

  /// Sets the status of `service` (known from then on).
  void set_serving(const std::string& service, bool serving);
  /// Sets the status of every known service.
  void set_serving(bool serving);
  /// Every service NOT_SERVING from now on (later settings are ignored), every Watch ends.
  void shutdown();

  grpc::Status Check(grpc::ServerContext* context,
                     const grpc::health::v1::HealthCheckRequest* request,
                     Response* response) override;
  grpc::Status Watch(grpc::ServerContext* context,
                     const grpc::health::v1::HealthCheckRequest* request,
                     grpc::ServerWriter<Response>* writer) override;

 private:
  Response::ServingStatus status_of(const std::string& service) const;  // m_ held

  mutable std::mutex m_;
  std::condition_variable changed_;
  std::map<std::string, Response::ServingStatus> status_;
  bool shut_down_ = false;
};

}  // namespace spg::server
