#pragma once
// One call of a Gripper method as raw bytes through gRPC's generic stub (so tests can send bytes
// that are no valid message, or call a method by its name): status, the spg-error-bin trailer and
// the serialized response. Used by tests/server and tests/security.
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "spg/v1/error.pb.h"

namespace spg::test {

struct RawReply {
  grpc::Status status;
  v1::ErrorDetail detail;
  std::string response;  ///< serialized response (OK only)
};

using Metadata = std::multimap<std::string, std::string>;

inline RawReply raw_call(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                         const Metadata& metadata, const std::string& request = {},
                         std::chrono::seconds deadline = std::chrono::seconds(60)) {
  grpc::GenericStub generic(channel);
  grpc::ClientContext c;
  c.set_deadline(std::chrono::system_clock::now() + deadline);
  for (const auto& [k, v] : metadata) c.AddMetadata(k, v);
  grpc::Slice slice(request.data(), request.size());
  grpc::ByteBuffer in(&slice, 1);
  grpc::ByteBuffer out;
  RawReply reply;
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  generic.UnaryCall(&c, "/spg.v1.Gripper/" + method, grpc::StubOptions(), &in, &out,
                    [&](grpc::Status s) {
                      std::lock_guard<std::mutex> lock(m);
                      reply.status = std::move(s);
                      done = true;
                      cv.notify_one();
                    });
  {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return done; });
  }
  const auto& md = c.GetServerTrailingMetadata();
  const auto it = md.find("spg-error-bin");
  if (it != md.end())
    reply.detail.ParseFromString(std::string(it->second.data(), it->second.size()));
  std::vector<grpc::Slice> slices;
  if (reply.status.ok() && out.Dump(&slices).ok())
    for (const auto& s : slices)
      reply.response.append(reinterpret_cast<const char*>(s.begin()), s.size());
  return reply;
}

}  // namespace spg::test
