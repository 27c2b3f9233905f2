#pragma once
// C++ client of spgd's spg.v1 Gripper service. Every call carries a deadline (the client's
// timeout) and either returns the response message or throws RpcError with the canonical status
// code, the message and the spg.v1.ErrorDetail the server attached. The gRPC stub and channel stay
// inside the implementation; only the generated messages are part of this interface.
#include <grpcpp/support/status_code_enum.h>

#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "spg/v1/error.pb.h"
#include "spg/v1/gripper.pb.h"

namespace spg::client {

class Client;

/// Name of a canonical status code as google/rpc/code.proto spells it ("OUT_OF_RANGE").
const char* status_code_name(grpc::StatusCode code);

/// A call that did not return OK.
class RpcError : public std::runtime_error {
 public:
  RpcError(grpc::StatusCode code, std::string status_message, v1::ErrorDetail detail,
           std::string status_details = {});

  grpc::StatusCode code() const noexcept { return code_; }
  const char* code_name() const noexcept { return status_code_name(code_); }
  /// The status message as the server sent it ("[REASON] text").
  const std::string& status_message() const noexcept { return status_message_; }
  /// The detail from the `spg-error-bin` trailer; its reason is recovered from the message's
  /// "[REASON]" prefix when the trailer is absent.
  const v1::ErrorDetail& detail() const noexcept { return detail_; }
  const std::string& reason() const noexcept { return detail_.reason(); }
  /// The serialised google.rpc.Status of the `grpc-status-details-bin` trailer (empty if none).
  const std::string& status_details() const noexcept { return status_details_; }

 private:
  grpc::StatusCode code_;
  std::string status_message_;
  v1::ErrorDetail detail_;
  std::string status_details_;
};

/// "CODE: REASON: text (field F)" for people: the "[REASON] " prefix of the message folded in,
/// the request field at fault appended when the text does not name it.
std::string describe(const RpcError& error);

/// Sees each OperationProgress of a *Stream call as it arrives, on the calling thread.
using ProgressFn = std::function<void(const v1::OperationProgress&)>;

struct ClientOptions {
  /// `{address, timeout}` as before the security options existed.
  ClientOptions(std::string address_ = "127.0.0.1:50051",
                std::chrono::milliseconds timeout_ = std::chrono::milliseconds(60000))
      : address(std::move(address_)), timeout(timeout_) {}
  std::string address;                ///< host:port of spgd
  std::chrono::milliseconds timeout;  ///< deadline of every call, from its start
  /// TLS when any of these is set: the CA that signed spgd's certificate (PEM file; empty: the
  /// system's roots), and this client's certificate and key for mutual TLS.
  std::string ca_file;
  std::string cert_file;
  std::string key_file;
  std::string token;     ///< bearer token sent as `authorization: Bearer ...` (empty: none)
  std::string lease_id;  ///< sent as `spg-lease` (empty: none)
  bool tls() const noexcept { return !ca_file.empty() || !cert_file.empty(); }
};

/// Reads a token file (the token, surrounding white space removed). Throws std::runtime_error.
std::string read_token_file(const std::string& path);

class Client {
 public:
  explicit Client(ClientOptions options = {});
  ~Client();
  Client(const Client&);
  Client& operator=(const Client&);
  Client(Client&&) noexcept;
  Client& operator=(Client&&) noexcept;

  const ClientOptions& options() const noexcept { return options_; }
  /// A client on the same channel whose calls use another deadline.
  Client with_timeout(std::chrono::milliseconds timeout) const;
  /// A client on the same channel whose calls carry this lease id.
  Client with_lease(std::string lease_id) const;
  /// Waits (at most the timeout) until the channel is connected; false if it never was.
  bool wait_connected() const;

  v1::FitSPAModelResponse fit_model(const v1::FitSPAModelRequest& request) const;
  v1::SenseStiffnessResponse sense(const v1::SenseStiffnessRequest& request = {}) const;
  v1::GraspResponse grasp(const v1::GraspRequest& request) const;
  /// The same operations through their *Stream RPCs: `progress` sees every step as it happens;
  /// the result (or RpcError) is the unary call's.
  v1::FitSPAModelResponse fit_model(const v1::FitSPAModelRequest& request,
                                    const ProgressFn& progress) const;
  v1::SenseStiffnessResponse sense(const v1::SenseStiffnessRequest& request,
                                   const ProgressFn& progress) const;
  v1::GraspResponse grasp(const v1::GraspRequest& request, const ProgressFn& progress) const;
  v1::ReleaseResponse release() const;
  v1::StopResponse stop() const;
  v1::GetStateResponse get_state() const;
  v1::GetInfoResponse get_info() const;

  v1::ListModelsResponse list_models() const;
  /// Empty id: the active model.
  v1::SpaModel get_model(const std::string& id = {}) const;
  /// Makes the model the active one of `side` (UNSPECIFIED: both fingers). A FitSPAModelRequest
  /// carries its side in the request (set_side).
  v1::SpaModel set_active_model(const std::string& id,
                                v1::FingerSide side = v1::FINGER_SIDE_UNSPECIFIED) const;
  /// limit 0: all, newest first.
  v1::ListProfilesResponse list_profiles(unsigned limit = 0) const;
  /// Empty id: the latest profile.
  v1::StiffnessProfile get_profile(const std::string& id = {}) const;
  v1::ListTemplatesResponse list_templates() const;
  v1::StiffnessTemplate get_template(const std::string& label) const;
  v1::ImportTemplateResponse import_template(const v1::ImportTemplateRequest& request) const;
  v1::ListOperationsResponse list_operations(unsigned limit = 0) const;
  v1::CalibrateCameraResponse calibrate_camera(const v1::CalibrateCameraRequest& request) const;

  v1::Lease acquire_lease() const;
  v1::Lease retain_lease(const std::string& lease_id) const;
  void return_lease(const std::string& lease_id) const;
  v1::TakeLeaseResponse take_lease() const;

 private:
  struct Impl;
  ClientOptions options_;
  std::shared_ptr<Impl> impl_;  ///< shared by copies: one channel
};

/// Holds the lease for its lifetime: acquires it (RpcError if held), retains it on a thread at
/// a third of its timeout, returns it on destruction. client() carries the lease id.
class LeaseKeeper {
 public:
  explicit LeaseKeeper(const Client& client);
  ~LeaseKeeper();
  LeaseKeeper(const LeaseKeeper&) = delete;
  LeaseKeeper& operator=(const LeaseKeeper&) = delete;
  const Client& client() const;
  const v1::Lease& lease() const noexcept;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace spg::client
