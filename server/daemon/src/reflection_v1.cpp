#include "reflection_v1.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include <set>

namespace spg::server {
namespace {

namespace pb = google::protobuf;
namespace rv1 = grpc::reflection::v1;
using Request = rv1::ServerReflectionRequest;
using Response = rv1::ServerReflectionResponse;

void error(Response* r, grpc::StatusCode code, const std::string& message) {
  r->mutable_error_response()->set_error_code(static_cast<int>(code));
  r->mutable_error_response()->set_error_message(message);
}

/// The file and, once each, every file it depends on (as gRPC's v1alpha service answers).
void add_file(const pb::FileDescriptor* file, std::set<std::string>& sent, Response* r) {
  if (!sent.insert(file->name()).second) return;
  pb::FileDescriptorProto proto;
  file->CopyTo(&proto);
  r->mutable_file_descriptor_response()->add_file_descriptor_proto(proto.SerializeAsString());
  for (int i = 0; i < file->dependency_count(); ++i) add_file(file->dependency(i), sent, r);
}

void answer(const Request& q, const std::vector<std::string>& services, Response* r) {
  std::set<std::string> sent;
  const pb::DescriptorPool* pool = pb::DescriptorPool::generated_pool();
  switch (q.message_request_case()) {
    case Request::kFileByFilename: {
      const auto* file = pool->FindFileByName(q.file_by_filename());
      if (file == nullptr) return error(r, grpc::StatusCode::NOT_FOUND, "File not found.");
      return add_file(file, sent, r);
    }
    case Request::kFileContainingSymbol: {
      const auto* file = pool->FindFileContainingSymbol(q.file_containing_symbol());
      if (file == nullptr) return error(r, grpc::StatusCode::NOT_FOUND, "Symbol not found.");
      return add_file(file, sent, r);
    }
    case Request::kFileContainingExtension: {
      const auto& e = q.file_containing_extension();
      const auto* type = pool->FindMessageTypeByName(e.containing_type());
      const auto* ext = type ? pool->FindExtensionByNumber(type, e.extension_number()) : nullptr;
      if (ext == nullptr) return error(r, grpc::StatusCode::NOT_FOUND, "Extension not found.");
      return add_file(ext->file(), sent, r);
    }
    case Request::kAllExtensionNumbersOfType: {
      const auto* type = pool->FindMessageTypeByName(q.all_extension_numbers_of_type());
      if (type == nullptr) return error(r, grpc::StatusCode::NOT_FOUND, "Type not found.");
      std::vector<const pb::FieldDescriptor*> extensions;
      pool->FindAllExtensions(type, &extensions);
      auto* out = r->mutable_all_extension_numbers_response();
      out->set_base_type_name(type->full_name());
      for (const auto* x : extensions) out->add_extension_number(x->number());
      return;
    }
    case Request::kListServices:
      for (const auto& name : services)
        r->mutable_list_services_response()->add_service()->set_name(name);
      return;
    default:
      return error(r, grpc::StatusCode::UNIMPLEMENTED, "The request is not implemented.");
  }
}

}  // namespace

grpc::Status ReflectionV1::ServerReflectionInfo(
    grpc::ServerContext*, grpc::ServerReaderWriter<Response, Request>* stream) {
  Request request;
  while (stream->Read(&request)) {
    Response response;
    response.set_valid_host(request.host());
    *response.mutable_original_request() = request;
    answer(request, services_, &response);
    if (!stream->Write(response)) break;
  }
  return grpc::Status::OK;
}

}  // namespace spg::server
