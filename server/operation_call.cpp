// The calls and replies both surfaces share.
#include "operation_call.h"

#include "common/error.h"
#include "request_id.h"

namespace graft::server {

using nlohmann::json;

// ----------------------------------------------------------------- calls --

OperationCall::OperationCall(Params params, const httplib::Request& http, const json_input::Limits& json_limits)
    : params_(std::move(params)),
      http_(&http),
      json_limits_(&json_limits),
      request_id_(http.get_header_value(request_id::kHeader)) {}  // set by the front door

OperationCall::OperationCall(Params params, json arguments, std::string request_id)
    : params_(std::move(params)), arguments_(std::move(arguments)), request_id_(std::move(request_id)) {}

const std::string& OperationCall::param(const std::string& name) const {
  for (const auto& [key, value] : params_) {
    if (key == name) return value;
  }
  throw Error(ErrorKind::Internal, "operation has no path parameter '" + name + "'");
}

const json& OperationCall::arguments() const {
  if (!arguments_) {
    if (http_->body.empty()) {
      arguments_ = json::object();
    } else {
      json body = json_input::parse(http_->body, *json_limits_);
      json_input::Reader(body).expect_object();
      arguments_ = std::move(body);
    }
  }
  return *arguments_;
}

bool OperationCall::accepts(const std::string& media_type) const {
  return http_ && http_->get_header_value("Accept").find(media_type) != std::string::npos;
}

const httplib::Request& OperationCall::http() const {
  if (!http_) throw Error(ErrorKind::Internal, "this operation is offered over HTTP only");
  return *http_;
}

// --------------------------------------------------------------- replies --

OperationReply OperationReply::json(nlohmann::json body, int status) {
  OperationReply reply;
  reply.status = status;
  reply.body = std::move(body);
  return reply;
}

OperationReply OperationReply::scene_json(const scene::Scene& scene, nlohmann::json body, int status) {
  OperationReply reply = json(std::move(body), status);
  reply.scene_version = scene.version().text();
  reply.body["scene_version"] = reply.scene_version;
  return reply;
}

OperationReply OperationReply::content(std::string bytes, std::string content_type, const scene::Scene* scene) {
  OperationReply reply;
  reply.kind = Kind::Bytes;
  reply.bytes = std::move(bytes);
  reply.content_type = std::move(content_type);
  if (scene) reply.scene_version = scene->version().text();
  return reply;
}

OperationReply OperationReply::empty(int status) {
  OperationReply reply;
  reply.kind = Kind::Empty;
  reply.status = status;
  return reply;
}

}  // namespace graft::server
