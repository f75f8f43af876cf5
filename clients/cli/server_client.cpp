#include "server_client.h"

#include <cstdlib>

namespace graft::cli {

ServerClient::ServerClient(const Options& o) : client_(o.server) {
  if (!client_.is_valid()) usage_error("bad --server URL '" + o.server + "'");
  client_.set_read_timeout(o.timeout_s, 0);
  client_.set_keep_alive(true);
  client_.set_tcp_nodelay(true);  // headers and body go in two writes: no Nagle delay
}

Reply ServerClient::post(const std::string& path, const nlohmann::json& body) {
  auto res = client_.Post(path.c_str(), body.dump(), "application/json");
  if (!res) {
    return {0, {{"error", {{"message", "cannot reach the server: " + httplib::to_string(res.error())}}}}, -1};
  }
  Reply reply{res->status, nlohmann::json::parse(res->body, nullptr, false), -1};
  if (res->has_header("Retry-After")) {
    // Seconds only; an HTTP date is read as absent and the caller's backoff applies.
    char* end = nullptr;
    const std::string value = res->get_header_value("Retry-After");
    const double seconds = std::strtod(value.c_str(), &end);
    if (end != value.c_str() && *end == '\0' && seconds >= 0) reply.retry_after_s = seconds;
  }
  return reply;
}

Reply ServerClient::get(const std::string& path) {
  auto res = client_.Get(path.c_str());
  if (!res) {
    return {0, {{"error", {{"message", "cannot reach the server: " + httplib::to_string(res.error())}}}}, -1};
  }
  return {res->status, nlohmann::json::parse(res->body, nullptr, false), -1};
}

nlohmann::json answer_request(const Options& o, const std::string& scene, const std::string& question,
                              const nlohmann::json& options) {
  nlohmann::json body = {{"scene_id", scene},   {"question", question}, {"backbone", o.backbone},
                         {"routing", o.routing}, {"method", o.method},   {"include_evidence", o.raw_json}};
  if (!options.empty()) body["options"] = options;
  if (o.k > 0) body["k"] = o.k;
  return body;
}

std::string error_message(const nlohmann::json& body) {
  if (body.is_object() && body.contains("error") && body["error"].is_object()) {
    return body["error"].value("message", body.dump());
  }
  return body.dump();
}

}  // namespace graft::cli
