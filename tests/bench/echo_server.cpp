// spg-bench-echo --address-file FILE: the benches' baseline, a bare gRPC sync server (the same
// gRPC build, server builder and signal handling as spgd, no work per call) on 127.0.0.1:0.
// Writes the bound address to FILE once serving; SIGTERM/SIGINT stop it (Shutdown, Wait).
#include <grpcpp/grpcpp.h>
#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>

#include "echo.grpc.pb.h"

namespace {

class EchoService final : public spg::bench::Echo::Service {
  grpc::Status Echo(grpc::ServerContext*, const spg::bench::EchoRequest* request,
                    spg::bench::EchoReply* reply) override {
    reply->mutable_payload()->assign(request->reply_bytes(), 'x');
    return grpc::Status::OK;
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || std::string(argv[1]) != "--address-file") {
    std::fprintf(stderr, "usage: %s --address-file FILE\n", argv[0]);
    return 2;
  }
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  EchoService service;
  int port = 0;
  grpc::ServerBuilder builder;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) return 1;
  const std::string file = argv[2], tmp = file + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << "127.0.0.1:" << port << "\n";
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) return 1;
  int sig = 0;
  while (sigwait(&signals, &sig) != 0) {
  }
  server->Shutdown(std::chrono::system_clock::now());
  server->Wait();
  std::remove(file.c_str());
  return 0;
}
