#include "health.hpp"

#include <chrono>
#include <optional>

namespace spg::server {

using Response = HealthService::Response;

void HealthService::set_serving(const std::string& service, bool serving) {
  {
    const std::lock_guard<std::mutex> lock(m_);
    if (shut_down_) return;
    status_[service] = serving ? Response::SERVING : Response::NOT_SERVING;
  }
  changed_.notify_all();
}

void HealthService::set_serving(bool serving) {
  {
    const std::lock_guard<std::mutex> lock(m_);
    if (shut_down_) return;
    for (auto& [name, status] : status_)
      status = serving ? Response::SERVING : Response::NOT_SERVING;
  }
  changed_.notify_all();
}

void HealthService::shutdown() {
  {
    const std::lock_guard<std::mutex> lock(m_);
    for (auto& [name, status] : status_) status = Response::NOT_SERVING;
    shut_down_ = true;
  }
  changed_.notify_all();
}

Response::ServingStatus HealthService::status_of(const std::string& service) const {
  const auto it = status_.find(service);
  return it == status_.end() ? Response::SERVICE_UNKNOWN : it->second;
}

grpc::Status HealthService::Check(grpc::ServerContext*,
                                  const grpc::health::v1::HealthCheckRequest* request,
                                  Response* response) {
  const std::lock_guard<std::mutex> lock(m_);
  const Response::ServingStatus status = status_of(request->service());
  if (status == Response::SERVICE_UNKNOWN)
    return grpc::Status(grpc::StatusCode::NOT_FOUND, "service name unknown");
  response->set_status(status);
  return grpc::Status::OK;
}

grpc::Status HealthService::Watch(grpc::ServerContext* context,
                                  const grpc::health::v1::HealthCheckRequest* request,
                                  grpc::ServerWriter<Response>* writer) {
  std::unique_lock<std::mutex> lock(m_);
  std::optional<Response::ServingStatus> sent;
  for (;;) {
    const Response::ServingStatus now = status_of(request->service());
    if (sent != now) {
      sent = now;
      Response r;
      r.set_status(now);
      lock.unlock();
      const bool written = writer->Write(r);
      lock.lock();
      if (!written) return grpc::Status(grpc::StatusCode::CANCELLED, "the watcher has gone");
      continue;  // it may have changed meanwhile
    }
    if (shut_down_) return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server shuts down");
    if (context->IsCancelled()) return grpc::Status::CANCELLED;
    // A cancelled call does not notify: look again every 100 ms.
    changed_.wait_for(lock, std::chrono::milliseconds(100));
  }
}

}  // namespace spg::server
