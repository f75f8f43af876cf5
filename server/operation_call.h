// One call of an operation and its reply, whichever surface made the call:
// REST fills the call from the HTTP request and writes the reply as the HTTP
// response; MCP fills it from a tool call's arguments and turns the reply (or
// the error thrown) into the tool's result. The handlers (routes.h) take a
// call and return a reply; the catalog (operations.h) lists them.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "http.h"
#include "common/json_input.h"
#include "scene/scene.h"

namespace graft::server {

// One call of an operation, from REST or from MCP.
class OperationCall {
 public:
  using Params = std::vector<std::pair<std::string, std::string>>;

  // A REST call: `http`'s body is parsed within `json_limits` when asked for.
  OperationCall(Params params, const httplib::Request& http, const json_input::Limits& json_limits);
  // An MCP call: the tool's arguments (an object), with the request id of
  // the HTTP request that carried it.
  OperationCall(Params params, nlohmann::json arguments, std::string request_id);

  // A {name} of the path (an MCP call gets them from its arguments).
  const std::string& param(const std::string& name) const;
  // The arguments as a JSON object: REST parses the body on the first call
  // (an empty body is {}; invalid JSON or a value beyond a limit throws
  // json_input::InputError, a 400 naming the pointer). Handlers that look a
  // scene up ask for it after, so an unknown scene is a 404 before a bad body.
  const nlohmann::json& arguments() const;
  const std::string& request_id() const { return request_id_; }
  // Whether the caller takes `media_type` (image/png) rather than JSON; MCP takes JSON.
  bool accepts(const std::string& media_type) const;
  // The HTTP request, for the operations only REST offers (query parameters,
  // conditional headers, raw uploads); an Internal error for an MCP call.
  const httplib::Request& http() const;

 private:
  Params params_;
  const httplib::Request* http_ = nullptr;
  const json_input::Limits* json_limits_ = nullptr;
  mutable std::optional<nlohmann::json> arguments_;
  std::string request_id_;
};

// What an operation answers: a JSON body or bytes, its status and headers,
// and the version of the scene it was computed on.
struct OperationReply {
  enum class Kind { Json, Bytes, Empty };
  Kind kind = Kind::Json;
  int status = 200;
  nlohmann::json body;       // a Json reply
  std::string bytes;         // a Bytes reply, of content_type
  std::string content_type;  // "image/png", "text/plain; ...", ...
  std::string scene_version;  // the X-Graft-Scene-Version header, when computed on a scene
  std::vector<std::pair<std::string, std::string>> headers;  // further headers

  static OperationReply json(nlohmann::json body, int status = 200);
  // A JSON result computed on `scene`: the version in the header and as the
  // body's "scene_version" member.
  static OperationReply scene_json(const scene::Scene& scene, nlohmann::json body, int status = 200);
  // Bytes computed on `scene` (or on none when it is null): the version in the header only.
  static OperationReply content(std::string bytes, std::string content_type, const scene::Scene* scene = nullptr);
  // A status with no body at all (MCP's 202 for a notification).
  static OperationReply empty(int status);
};

using OperationHandler = std::function<OperationReply(const OperationCall&)>;

}  // namespace graft::server
