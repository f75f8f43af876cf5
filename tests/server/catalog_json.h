// The operation catalog (server/operations.h) as the binary builds it from a
// config file, and written as the JSON the openapi/ checks read
// (catalog_check.mjs, check_responses.mjs --catalog).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "config.h"
#include "metrics.h"
#include "operations.h"
#include "routes.h"
#include "scene_registry.h"

namespace graft::testing {

// The catalog built from `config_file`, as the binary builds it at start.
class InProcessCatalog {
 public:
  explicit InProcessCatalog(const std::filesystem::path& config_file)
      : config_(server::load_config(config_file)), context_{config_, registry_, metrics_}, catalog_(context_) {}
  const server::Catalog& catalog() const { return catalog_; }

 private:
  server::Config config_;
  server::SceneRegistry registry_;
  server::ServerMetrics metrics_;
  server::ServerContext context_;
  server::Catalog catalog_;
};

inline std::string access_name(server::Access access) {
  switch (access) {
    case server::Access::Open: return "open";
    case server::Access::Api: return "api";
    case server::Access::Admin: return "admin";
  }
  return "";
}

inline std::string body_name(server::Body body) {
  switch (body) {
    case server::Body::None: return "none";
    case server::Body::Optional: return "optional";
    case server::Body::Required: return "required";
  }
  return "";
}

// {"operations": [{name, operation_id, method, path, access, body,
// body_media_types, request_schema, replies: [{status, media_type, schema}]}]}
inline nlohmann::json catalog_json(const server::Catalog& catalog) {
  nlohmann::json operations = nlohmann::json::array();
  for (const server::Operation& op : catalog.operations()) {
    nlohmann::json replies = nlohmann::json::array();
    for (const server::SuccessReply& reply : op.replies) {
      replies.push_back({{"status", reply.status}, {"media_type", reply.media_type}, {"schema", reply.schema}});
    }
    operations.push_back({{"name", op.name},
                          {"operation_id", op.operation_id},
                          {"method", op.method},
                          {"path", op.documented_path()},
                          {"access", access_name(op.access)},
                          {"body", body_name(op.body)},
                          {"body_media_types", op.body_media_types},
                          {"request_schema", op.request_schema},
                          {"replies", std::move(replies)}});
  }
  return {{"operations", std::move(operations)}};
}

}  // namespace graft::testing
