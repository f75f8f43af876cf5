#include <algorithm>
#include <string_view>

#include "error_mapping.h"
#include "request_id.h"
#include "router.h"

namespace graft::server {
using nlohmann::json;

namespace {

std::vector<std::string_view> split_path(std::string_view path) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (start <= path.size()) {
    size_t end = path.find('/', start);
    if (end == std::string_view::npos) end = path.size();
    if (end > start) parts.push_back(path.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

bool is_parameter(const std::string& segment) {
  return segment.size() > 2 && segment.front() == '{' && segment.back() == '}';
}

const std::string kGet = "GET";
constexpr char kSceneVersionHeader[] = "X-Graft-Scene-Version";

}  // namespace

Router::Router(const Catalog& catalog, const json_input::Limits& json_limits) : json_limits_(json_limits) {
  for (const Operation& operation : catalog.operations()) add(operation);
}

bool Router::is_admin(const Match& match) const {
  return match.route >= 0 && routes_[static_cast<size_t>(match.route)].operation->access == Access::Admin;
}

bool Router::accepts_archive(const Match& match) const {
  return match.route >= 0 && routes_[static_cast<size_t>(match.route)].operation->accepts_archive();
}

bool Router::is_open(const Match& match) const {
  return match.pattern >= 0 && pattern_rules_[static_cast<size_t>(match.pattern)].open;
}

bool Router::checks_host(const Match& match) const {
  return match.pattern < 0 || pattern_rules_[static_cast<size_t>(match.pattern)].checks_host;
}

// Operations that fix a parameter of one pattern (the five tools) share its route.
void Router::add(const Operation& operation) {
  auto known = std::find(patterns_.begin(), patterns_.end(), operation.path);
  if (known == patterns_.end()) {
    known = patterns_.insert(patterns_.end(), operation.path);
    pattern_rules_.emplace_back();
  }
  const int pattern = static_cast<int>(known - patterns_.begin());
  Pattern& rules = pattern_rules_[static_cast<size_t>(pattern)];
  rules.open = rules.open && operation.access == Access::Open;
  rules.checks_host = rules.checks_host || operation.checks_host;
  for (const Route& route : routes_) {
    if (route.pattern == pattern && route.method == operation.method) return;
  }
  Route route{operation.method, pattern, {}, 0, &operation};
  for (std::string_view part : split_path(operation.path)) {
    route.segments.emplace_back(part);
    if (!is_parameter(route.segments.back())) ++route.literal_count;
  }
  routes_.push_back(std::move(route));
}

bool Router::matches(const Route& route, const std::vector<std::string_view>& parts) {
  if (route.segments.size() != parts.size()) return false;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!is_parameter(route.segments[i]) && route.segments[i] != parts[i]) return false;
  }
  return true;
}

Router::Match Router::match(const std::string& http_method, const std::string& path) const {
  const std::string& method = http_method == "HEAD" ? kGet : http_method;

  // The most literal matching route wins, so /frames/rank beats /frames/{index}.
  Match found;
  found.parts = split_path(path);
  const std::vector<std::string_view>& parts = found.parts;
  const Route* best = nullptr;
  const Route* best_of_path = nullptr;
  for (size_t r = 0; r < routes_.size(); ++r) {
    const Route& route = routes_[r];
    if (!matches(route, parts)) continue;
    if (!best_of_path || route.literal_count > best_of_path->literal_count) best_of_path = &route;
    if (route.method == method && (!best || route.literal_count > best->literal_count)) {
      best = &route;
      found.route = static_cast<int>(r);
    }
  }
  if (best_of_path) found.pattern = best_of_path->pattern;
  return found;
}

std::string Router::allow(const std::string& path) const {
  const std::vector<std::string_view> parts = split_path(path);
  std::vector<std::string> methods;
  for (const Route& route : routes_) {
    if (matches(route, parts) && std::find(methods.begin(), methods.end(), route.method) == methods.end())
      methods.push_back(route.method);
  }
  if (methods.empty()) return "";
  methods.push_back("OPTIONS");
  std::string out;
  for (const std::string& m : methods) out += (out.empty() ? "" : ", ") + m;
  return out;
}

void Router::dispatch(const Match& match, const httplib::Request& http, httplib::Response& res) const {
  try {
    run(match, http, res);
  } catch (...) {
    send_exception(res, std::current_exception(), http.get_header_value(request_id::kHeader));
  }
}

void Router::run(const Match& match, const httplib::Request& http, httplib::Response& res) const {
  if (match.route < 0) {
    if (match.pattern >= 0) {
      throw MethodNotAllowed("method " + http.method + " is not allowed on " + http.path, allow(http.path));
    }
    throw Error(ErrorKind::NotFound, "no route for " + http.method + " " + http.path);
  }
  const Route& route = routes_[static_cast<size_t>(match.route)];
  const std::vector<std::string_view>& parts = match.parts;
  OperationCall::Params params;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& segment = route.segments[i];
    if (is_parameter(segment)) params.emplace_back(segment.substr(1, segment.size() - 2), std::string(parts[i]));
  }
  send_reply(res, route.operation->handler(OperationCall(std::move(params), http, json_limits_)));
}

void send_reply(httplib::Response& res, const OperationReply& reply) {
  if (!reply.scene_version.empty()) res.set_header(kSceneVersionHeader, reply.scene_version);
  for (const auto& [name, value] : reply.headers) res.set_header(name, value);
  switch (reply.kind) {
    case OperationReply::Kind::Json:
      send_json(res, reply.body, reply.status);
      break;
    case OperationReply::Kind::Bytes:
      res.status = reply.status;
      res.set_content(reply.bytes, reply.content_type);
      break;
    case OperationReply::Kind::Empty:
      res.status = reply.status;
      break;
  }
}

}  // namespace graft::server
