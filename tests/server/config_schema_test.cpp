// openapi/config.schema.json and the server agree on what a config is: the
// shipped config/graft.json passes both, and each broken variant is refused by
// both - the schema (ajv in 2020-12 mode, from `npm ci --prefix openapi`) and
// the real binary (exit code 2). Without node or the packages the test skips,
// and fails under CI=true.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "fixtures.h"
#include "node_tooling.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const fs::path kOpenApiDir = GRAFT_OPENAPI_DIR;

bool schema_accepts(const fs::path& config) {
  const std::string command = (kOpenApiDir / "node_modules" / ".bin" / "ajv").string() +
                              " validate --spec=draft2020 -s " + (kOpenApiDir / "config.schema.json").string() +
                              " -d " + config.string() + " > /dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

int server_exit_code(const fs::path& config) {
  std::string out, err;
  return run_to_exit({GRAFT_SERVER_BINARY, "--config", config.string(), "--print-config"}, out, err, 30);
}

TEST(ConfigSchema, AgreesWithTheServer) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "ajv", "ajv-cli");
  const fs::path dir = make_temp_dir("config_schema");
  EXPECT_TRUE(schema_accepts(GRAFT_CONFIG_FILE));
  EXPECT_EQ(server_exit_code(GRAFT_CONFIG_FILE), 0);

  std::ifstream in(GRAFT_CONFIG_FILE);
  const json shipped = json::parse(in);
  const std::vector<std::pair<std::string, json>> broken = {
      {"unknown key", {{"server", {{"prot", 8080}}}}},
      {"port out of range", {{"server", {{"port", 70000}}}}},
      {"no worker threads", {{"server", {{"threads", 0}}}}},
      {"tiny body limit", {{"server", {{"body_limit_bytes", 10}}}}},
      {"port as text", {{"server", {{"port", "8080"}}}}},
      {"cors origin with a path", {{"server", {{"cors_allowed_origins", {"https://app.example/ui"}}}}}},
      {"cors wildcard", {{"server", {{"cors_allowed_origins", {"*"}}}}}},
      {"allowed host with a port", {{"server", {{"allowed_hosts", {"graft.example:8080"}}}}}},
      {"allowed hosts as text", {{"server", {{"allowed_hosts", "localhost"}}}}},
      {"key variable as a number", {{"server", {{"api_keys_env", 5}}}}},
      {"opt-out as text", {{"server", {{"allow_unauthenticated", "yes"}}}}},
      {"empty synonym", {{"synonyms", {{"sofa bed", ""}}}}},
      {"corners out of range", {{"ego", {{"min_corners", 9}}}}},
      {"cosine out of range", {{"ego", {{"cos_tau", 1.5}}}}},
      {"model url scheme", {{"model", {{"base_url", "ftp://model/v1"}}}}},
      {"too many retries", {{"model", {{"retries", 11}}}}},
      {"no connect time", {{"model", {{"connect_timeout_s", 0}}}}},
      {"tiny reply limit", {{"model", {{"max_reply_bytes", 10}}}}},
      {"no video frames", {{"answer", {{"video_frames", 0}}}}},
      {"unknown answer key", {{"answer", {{"frames", 8}}}}},
      {"canvas over the cap", {{"bev", {{"max_width", 20000}}}}},
      {"depth of one", {{"limits", {{"request_json", {{"max_depth", 1}}}}}}},
      {"unknown limit", {{"limits", {{"scene_json", {{"max_keys", 5}}}}}}},
  };
  for (const auto& [name, patch] : broken) {
    json config = shipped;
    config.merge_patch(patch);
    const fs::path file = dir / (name + ".json");
    write_json(file, config);
    EXPECT_FALSE(schema_accepts(file)) << name << ": the schema accepts what it should refuse";
    EXPECT_EQ(server_exit_code(file), 2) << name << ": the server accepts what it should refuse";
  }
  // A missing key: refused by both.
  json missing = shipped;
  missing["model"].erase("max_images");
  write_json(dir / "missing.json", missing);
  EXPECT_FALSE(schema_accepts(dir / "missing.json"));
  EXPECT_EQ(server_exit_code(dir / "missing.json"), 2);
  json no_answer = shipped;
  no_answer.erase("answer");
  write_json(dir / "no_answer.json", no_answer);
  EXPECT_FALSE(schema_accepts(dir / "no_answer.json"));
  EXPECT_EQ(server_exit_code(dir / "no_answer.json"), 2);
}

}  // namespace
}  // namespace graft::testing
