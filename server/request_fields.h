// Typed reading of a JSON request body at the server's edge: every route uses
// these, so a missing, mistyped or unknown field always gets the same 400
// naming it.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/error.h"

namespace graft::server {

// Refuses keys the route does not know, so a misspelt optional field is an
// error instead of a silently ignored one.
inline void check_keys(const nlohmann::json& body, const std::set<std::string>& known) {
  for (const auto& item : body.items())
    if (!known.count(item.key())) throw Error(ErrorKind::InvalidRequest, "unknown field '" + item.key() + "'");
}

inline std::string required_string(const nlohmann::json& body, const std::string& field) {
  if (!body.contains(field)) throw Error(ErrorKind::InvalidRequest, "'" + field + "' is required");
  if (!body[field].is_string() || body[field].get_ref<const std::string&>().empty())
    throw Error(ErrorKind::InvalidRequest, "'" + field + "' must be a non-empty string");
  return body[field];
}

inline std::string optional_string(const nlohmann::json& body, const std::string& field,
                                   const std::string& fallback) {
  return body.contains(field) ? required_string(body, field) : fallback;
}

inline std::vector<std::string> string_list(const nlohmann::json& body, const std::string& field) {
  std::vector<std::string> out;
  if (!body.contains(field)) return out;
  if (!body[field].is_array()) throw Error(ErrorKind::InvalidRequest, "'" + field + "' must be an array of strings");
  for (size_t i = 0; i < body[field].size(); ++i) {
    const nlohmann::json& item = body[field][i];
    if (!item.is_string() || item.get_ref<const std::string&>().empty())
      throw Error(ErrorKind::InvalidRequest,
                  "'" + field + "[" + std::to_string(i) + "]' must be a non-empty string");
    out.push_back(item);
  }
  return out;
}

inline std::optional<long> optional_integer(const nlohmann::json& body, const std::string& field) {
  if (!body.contains(field)) return std::nullopt;
  if (!body[field].is_number_integer()) throw Error(ErrorKind::InvalidRequest, "'" + field + "' must be an integer");
  return body[field].get<long>();
}

}  // namespace graft::server
