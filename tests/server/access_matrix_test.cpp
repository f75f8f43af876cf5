// Every operation the real graft-server binary describes (GET /openapi.yaml)
// called with no key, a wrong key, an inbound API key and an admin key: each
// cell answers as the operation's access demands. Open operations (probes,
// preflights, the inspector's files, the description) admit any caller; API
// operations want an inbound key (401 with WWW-Authenticate otherwise, the
// admin key included); admin operations want an admin key (401 otherwise, 403
// for everyone when no admin key is configured). Without any inbound key the
// API operations are open. Admitted calls carry a valid request, so they must
// succeed (2xx). The fixture table names every operation: one the description
// lists and the table lacks fails the test, so no new route skips the matrix.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <vector>

#include "fixtures.h"
#include "http_helpers.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";
const std::string kApiKey = "matrix-api-key";
const std::string kAdminKey = "matrix-admin-key";

enum class Access { Open, Api, Admin };

const char* name(Access access) {
  switch (access) {
    case Access::Open: return "open";
    case Access::Api: return "api";
    case Access::Admin: return "admin";
  }
  return "?";
}

// One operation of the served description: "METHOD /template", and the
// access its `security` declares (absent: the document's default, an API key).
struct DescribedOperation {
  std::string key;
  std::string method;
  std::string path_template;
  Access access = Access::Api;
};

// The operations under `paths:` of the served YAML. It is written one path
// per two-space line, one method per four-space line, each operation's
// `security:` at six spaces: a line reader is enough, and finding no
// operation fails the test.
std::vector<DescribedOperation> described_operations(const std::string& yaml) {
  static const std::regex path_line(R"(^  (/\S*):\s*$)");
  static const std::regex method_line(R"(^    (get|put|post|delete|options|head|patch):\s*$)");
  static const std::regex security_line(R"(^      security:\s*(\S.*)?$)");
  std::vector<DescribedOperation> operations;
  std::istringstream in(yaml);
  std::string line, path;
  bool in_paths = false, security_follows = false;
  std::smatch m;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') in_paths = line.rfind("paths:", 0) == 0;
    if (!in_paths) continue;
    if (security_follows) {
      security_follows = false;
      if (line.find("adminKey") != std::string::npos) operations.back().access = Access::Admin;
    }
    if (std::regex_match(line, m, path_line)) {
      path = m[1];
    } else if (std::regex_match(line, m, method_line)) {
      std::string method = m[1];
      for (char& c : method) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      operations.push_back({method + " " + path, method, path, Access::Api});
    } else if (!operations.empty() && std::regex_match(line, m, security_line)) {
      const std::string inline_value = m[1];
      if (inline_value == "[]") operations.back().access = Access::Open;
      if (inline_value.empty()) security_follows = true;
    }
  }
  return operations;
}

// What the table says of one operation: its access and a valid request.
struct Fixture {
  Access access;
  std::string path;  // the template with its parameters filled in
  json body;         // null: no body
};

// The concrete path of each template (the operations' OPTIONS use it too).
const std::map<std::string, std::string>& concrete_paths() {
  static const std::map<std::string, std::string> paths = {
      {"/v1/scenes/{scene_id}", "/v1/scenes/apartment"},
      {"/v1/scenes/{scene_id}/graph", "/v1/scenes/apartment/graph"},
      {"/v1/scenes/{scene_id}/tools/count", "/v1/scenes/apartment/tools/count"},
      {"/v1/scenes/{scene_id}/tools/size", "/v1/scenes/apartment/tools/size"},
      {"/v1/scenes/{scene_id}/tools/distance", "/v1/scenes/apartment/tools/distance"},
      {"/v1/scenes/{scene_id}/tools/proximity", "/v1/scenes/apartment/tools/proximity"},
      {"/v1/scenes/{scene_id}/tools/room", "/v1/scenes/apartment/tools/room"},
      {"/v1/scenes/{scene_id}/bev/relative-direction", "/v1/scenes/apartment/bev/relative-direction"},
      {"/v1/scenes/{scene_id}/bev/route", "/v1/scenes/apartment/bev/route"},
      {"/v1/scenes/{scene_id}/frames", "/v1/scenes/apartment/frames"},
      {"/v1/scenes/{scene_id}/frames/{index}/image", "/v1/scenes/apartment/frames/0/image"},
      {"/v1/scenes/{scene_id}/frames/rank", "/v1/scenes/apartment/frames/rank"},
      {"/v1/scenes/{scene_id}/appearance-order", "/v1/scenes/apartment/appearance-order"},
      {"/v1/models/graft/{scene_id}", "/v1/models/graft/apartment"},
      {"/inspector/{file}", "/inspector/inspector.js"},
  };
  return paths;
}

json frame_upload() {
  return {{"frames",
           {{{"index", 9},
             {"timestamp", 9.0},
             {"world_from_cam", {{"rotation", {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, {"translation", {1, -1, 1.5}}}},
             {"intrinsics", {{"fx", 500}, {"fy", 500}, {"cx", 320}, {"cy", 240}, {"width", 640}, {"height", 480}}}}}}};
}

// Every operation but the preflights, by "METHOD /template". The writes go to
// scenes of their own (created by the admin before the matrix runs), so each
// admitted write finds what it needs: the frames go to a scene the API owns,
// the delete removes one.
const std::map<std::string, Fixture>& fixtures() {
  const json count_turn = json::array({{{"role", "user"}, {"content", "How many chair(s) are in this room?"}}});
  static const std::map<std::string, Fixture> table = {
      {"GET /health", {Access::Open, "/health", nullptr}},
      {"GET /ready", {Access::Open, "/ready", nullptr}},
      {"GET /metrics", {Access::Api, "/metrics", nullptr}},
      {"GET /v1/scenes", {Access::Api, "/v1/scenes", nullptr}},
      {"GET /v1/scenes/{scene_id}", {Access::Api, "/v1/scenes/apartment", nullptr}},
      {"PUT /v1/scenes/{scene_id}", {Access::Admin, "/v1/scenes/matrix_put", studio_scene()}},
      {"DELETE /v1/scenes/{scene_id}", {Access::Admin, "/v1/scenes/matrix_delete", nullptr}},
      {"POST /v1/admin/reload", {Access::Admin, "/v1/admin/reload", nullptr}},
      {"GET /v1/scenes/{scene_id}/graph", {Access::Api, "/v1/scenes/apartment/graph", nullptr}},
      {"GET /v1/tools", {Access::Api, "/v1/tools", nullptr}},
      {"POST /v1/scenes/{scene_id}/tools/count", {Access::Api, "/v1/scenes/apartment/tools/count", {{"class", "chair"}}}},
      {"POST /v1/scenes/{scene_id}/tools/size", {Access::Api, "/v1/scenes/apartment/tools/size", {{"class", "sofa"}}}},
      {"POST /v1/scenes/{scene_id}/tools/distance",
       {Access::Api, "/v1/scenes/apartment/tools/distance", {{"class_a", "sofa"}, {"class_b", "tv"}}}},
      {"POST /v1/scenes/{scene_id}/tools/proximity",
       {Access::Api, "/v1/scenes/apartment/tools/proximity", {{"anchor", "sofa"}, {"candidates", {"tv", "bed"}}}}},
      {"POST /v1/scenes/{scene_id}/tools/room", {Access::Api, "/v1/scenes/apartment/tools/room", json::object()}},
      {"POST /v1/scenes/{scene_id}/bev/relative-direction",
       {Access::Api, "/v1/scenes/apartment/bev/relative-direction",
        {{"standing", "sofa"}, {"facing", "tv"}, {"target", "stove"}}}},
      {"POST /v1/scenes/{scene_id}/bev/route",
       {Access::Api, "/v1/scenes/apartment/bev/route", {{"start", "bed"}, {"facing", "wardrobe"}, {"target", "sofa"}}}},
      {"GET /v1/scenes/{scene_id}/frames", {Access::Api, "/v1/scenes/apartment/frames", nullptr}},
      {"POST /v1/scenes/{scene_id}/frames", {Access::Admin, "/v1/scenes/matrix_frames/frames", frame_upload()}},
      {"GET /v1/scenes/{scene_id}/frames/{index}/image", {Access::Api, "/v1/scenes/apartment/frames/0/image", nullptr}},
      {"POST /v1/scenes/{scene_id}/frames/rank",
       {Access::Api, "/v1/scenes/apartment/frames/rank", {{"classes", {"sofa"}}, {"k", 2}}}},
      {"POST /v1/scenes/{scene_id}/appearance-order",
       {Access::Api, "/v1/scenes/apartment/appearance-order", {{"classes", {"bed", "sofa"}}}}},
      {"POST /v1/answer",
       {Access::Api, "/v1/answer", {{"scene_id", "apartment"}, {"question", "How many chair(s) are in this room?"}}}},
      {"GET /v1/models", {Access::Api, "/v1/models", nullptr}},
      {"GET /v1/models/graft/{scene_id}", {Access::Api, "/v1/models/graft/apartment", nullptr}},
      {"POST /v1/chat/completions", {Access::Api, "/v1/chat/completions", {{"model", "graft/apartment"}, {"messages", count_turn}}}},
      {"GET /", {Access::Open, "/", nullptr}},
      {"GET /inspector/{file}", {Access::Open, "/inspector/inspector.js", nullptr}},
      {"GET /openapi.yaml", {Access::Open, "/openapi.yaml", nullptr}},
      {"POST /mcp", {Access::Api, "/mcp", {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "ping"}}}},
  };
  return table;
}

// The four callers of every cell.
enum class Caller { NoKey, WrongKey, ApiKey, AdminKey };
const std::vector<std::pair<Caller, std::string>> kCallers = {
    {Caller::NoKey, "no key"}, {Caller::WrongKey, "a wrong key"}, {Caller::ApiKey, "the API key"},
    {Caller::AdminKey, "the admin key"}};

httplib::Headers headers_of(Caller caller) {
  switch (caller) {
    case Caller::NoKey: return {};
    case Caller::WrongKey: return {{"Authorization", "Bearer not-a-configured-key"}};
    case Caller::ApiKey: return {{"Authorization", "Bearer " + kApiKey}};
    case Caller::AdminKey: return {{"Authorization", "Bearer " + kAdminKey}};
  }
  return {};
}

// Which keys the server under test holds.
struct Keys {
  bool api = false;
  bool admin = false;
};

// What one cell must answer: admitted (2xx), 401 with WWW-Authenticate, or 403.
enum class Verdict { Admitted, Unauthenticated, Forbidden };

Verdict expected(Access access, Caller caller, Keys keys) {
  switch (access) {
    case Access::Open:
      return Verdict::Admitted;
    case Access::Api:
      if (!keys.api || caller == Caller::ApiKey) return Verdict::Admitted;
      return Verdict::Unauthenticated;  // the admin key is no inbound key
    case Access::Admin:
      if (!keys.admin) return Verdict::Forbidden;
      return caller == Caller::AdminKey ? Verdict::Admitted : Verdict::Unauthenticated;
  }
  return Verdict::Forbidden;
}

httplib::Result call(httplib::Client& client, const std::string& method, const std::string& path, const json& body,
                     const httplib::Headers& headers) {
  const std::string text = body.is_null() ? std::string() : body.dump();
  if (method == "GET") return client.Get(path.c_str(), headers);
  if (method == "POST") return client.Post(path.c_str(), headers, text, "application/json");
  if (method == "PUT") return client.Put(path.c_str(), headers, text, "application/json");
  if (method == "DELETE") return client.Delete(path.c_str(), headers);
  if (method == "OPTIONS") return client.Options(path.c_str(), headers);
  throw std::invalid_argument("the matrix has no client call for " + method);
}

class AccessMatrix : public ::testing::Test {
 protected:
  void start(Keys keys) {
    keys_ = keys;
    dir_ = make_temp_dir("access_matrix");
    std::ofstream(dir_ / "api.keys") << kApiKey << "\n";
    std::ofstream(dir_ / "admin.keys") << kAdminKey << "\n";
    // The *_env names are unset, so the process environment cannot add keys.
    json server = {{"api_keys_env", "GRAFT_MATRIX_UNSET_KEYS"}, {"admin_keys_env", "GRAFT_MATRIX_UNSET_KEYS"}};
    if (keys.api) server["api_keys_file"] = (dir_ / "api.keys").string();
    if (keys.admin) server["admin_keys_file"] = (dir_ / "admin.keys").string();
    write_config(dir_ / "graft.json", {{"server", server}, {"live", {{"data_dir", (dir_ / "live").string()}}}});
    server_ = std::make_unique<ServerProcess>(
        std::vector<std::string>{GRAFT_SERVER_BINARY, "--config", (dir_ / "graft.json").string(), "--scenes",
                                 kSampleScene, "--port", "0"},
        dir_ / "server.log");
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_read_timeout(30, 0);
    ASSERT_TRUE(wait_until_ready(*client_)) << server_->log();
    if (keys.admin) {
      for (const char* id : {"matrix_delete", "matrix_frames"}) {
        const auto created = call(*client_, "PUT", std::string("/v1/scenes/") + id, studio_scene(),
                                  headers_of(Caller::AdminKey));
        ASSERT_TRUE(created && created->status == 201) << id << ": " << (created ? created->body : "no reply");
      }
    }
  }

  // The operations the binary describes, each checked against the table.
  std::vector<DescribedOperation> operations() {
    const auto reply = client_->Get("/openapi.yaml");  // open: no key needed
    EXPECT_TRUE(reply && reply->status == 200);
    if (!reply || reply->status != 200) return {};
    std::vector<DescribedOperation> described = described_operations(reply->body);
    EXPECT_GT(described.size(), 20u) << "the served description lists too few operations to be read right";
    for (const DescribedOperation& op : described) {
      if (op.method == "OPTIONS") {
        EXPECT_EQ(op.access, Access::Open) << op.key << ": a preflight needs no key";
        EXPECT_TRUE(op.path_template.find('{') == std::string::npos || concrete_paths().count(op.path_template))
            << op.path_template << " has no concrete path in the matrix's table";
        continue;
      }
      const auto fixture = fixtures().find(op.key);
      if (fixture == fixtures().end()) {
        ADD_FAILURE() << op.key << " is described but missing from the access matrix's fixture table";
        continue;
      }
      EXPECT_EQ(name(fixture->second.access), std::string(name(op.access)))
          << op.key << ": the table's access is not the one the description's security declares";
    }
    for (const auto& [key, fixture] : fixtures()) {
      const bool listed = std::any_of(described.begin(), described.end(),
                                      [&key = key](const DescribedOperation& op) { return op.key == key; });
      EXPECT_TRUE(listed) << key << " is in the matrix's table but not in the served description";
    }
    return described;
  }

  void check_every_cell() {
    int cells = 0;
    for (const DescribedOperation& op : operations()) {
      const bool preflight = op.method == "OPTIONS";
      const auto fixture = fixtures().find(op.key);
      if (!preflight && fixture == fixtures().end()) continue;  // reported above
      const auto concrete = concrete_paths().find(op.path_template);
      const std::string path = !preflight ? fixture->second.path
                               : concrete == concrete_paths().end() ? op.path_template : concrete->second;
      const Access access = preflight ? Access::Open : fixture->second.access;
      const json body = preflight ? json(nullptr) : fixture->second.body;
      for (const auto& [caller, caller_name] : kCallers) {
        const auto reply = call(*client_, op.method, path, body, headers_of(caller));
        const std::string cell = op.key + " (" + name(access) + ") with " + caller_name;
        ++cells;
        if (!reply) {
          ADD_FAILURE() << cell << ": no reply";
          continue;
        }
        switch (expected(access, caller, keys_)) {
          case Verdict::Admitted:
            EXPECT_TRUE(reply->status >= 200 && reply->status < 300)
                << cell << " must be admitted and succeed, got " << reply->status << ": " << reply->body.substr(0, 300);
            break;
          case Verdict::Unauthenticated:
            EXPECT_EQ(reply->status, 401) << cell << ": " << reply->body.substr(0, 300);
            EXPECT_EQ(reply->get_header_value("WWW-Authenticate"), "Bearer realm=\"graft\"") << cell;
            EXPECT_NE(reply->body.find("\"authentication_error\""), std::string::npos) << cell << ": " << reply->body;
            break;
          case Verdict::Forbidden:
            EXPECT_EQ(reply->status, 403) << cell << ": " << reply->body.substr(0, 300);
            EXPECT_NE(reply->body.find("\"permission_error\""), std::string::npos) << cell << ": " << reply->body;
            break;
        }
      }
    }
    EXPECT_GE(cells, 4 * static_cast<int>(fixtures().size())) << "every table entry is a row of four cells";
  }

  Keys keys_;
  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(AccessMatrix, WithInboundAndAdminKeys) {
  start({/*api=*/true, /*admin=*/true});
  if (HasFatalFailure()) return;
  check_every_cell();
}

TEST_F(AccessMatrix, WithInboundKeysAndNoAdminKeysEveryWriteIsForbidden) {
  start({/*api=*/true, /*admin=*/false});
  if (HasFatalFailure()) return;
  check_every_cell();
}

TEST_F(AccessMatrix, WithoutInboundKeysTheApiIsOpenAndWritesStillNeedTheAdminKey) {
  start({/*api=*/false, /*admin=*/true});
  if (HasFatalFailure()) return;
  check_every_cell();
}

}  // namespace
}  // namespace graft::testing
