// Overrides from --set and GRAFT__SECTION__KEY: in process through
// resolve_config, and through the real binary (--print-config, exit codes).
#include <gtest/gtest.h>
#include <stdio.h>
#include <stdlib.h>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "config.h"
#include "config_overrides.h"
#include "server_process.h"

namespace graft::server {
namespace {
using nlohmann::json;

Config resolve_with(const std::vector<std::string>& set_flags,
                    std::vector<const char*> environment) {
  CommandLine cl;
  cl.set_flags = set_flags;
  environment.push_back(nullptr);
  return resolve_config(cl, GRAFT_CONFIG_FILE, "/sample", environment.data());
}

std::string refusal(const std::vector<std::string>& set_flags,
                    const std::vector<const char*>& environment) {
  try {
    resolve_with(set_flags, environment);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "override accepted";
  return "";
}

TEST(ConfigOverrides, EnvironmentAndFlagsSetTypedValues) {
  const Config c = resolve_with({"model.timeout_s=12.5", "model.attempt_timeout_s=12.5", "server.access_log=false"},
                                {"GRAFT__MODEL__BASE_URL=http://vllm:8000/v1",
                                 "GRAFT__SERVER__PORT=9090", "GRAFT__SCENES=[\"/scenes\"]",
                                 "GRAFT_MODEL_API_KEY=not-a-setting", "PATH=/bin"});
  EXPECT_EQ(c.model.client.base_url, "http://vllm:8000/v1");
  EXPECT_EQ(c.connection.port, 9090);
  EXPECT_DOUBLE_EQ(c.model.client.timeout_s, 12.5);
  EXPECT_FALSE(c.connection.access_log);
  ASSERT_EQ(c.scene_loading.scenes.size(), 1u);
  EXPECT_EQ(c.scene_loading.scenes[0], "/scenes");
  EXPECT_EQ(c.effective["model"]["base_url"], "http://vllm:8000/v1");
}

TEST(ConfigOverrides, FlagsWinOverTheEnvironment) {
  const Config c = resolve_with({"server.threads=4"}, {"GRAFT__SERVER__THREADS=32"});
  EXPECT_EQ(c.connection.threads, 4);
}

TEST(ConfigOverrides, ValuesAreValidatedLikeTheFile) {
  EXPECT_NE(refusal({"server.port=\"8080\""}, {}).find("/server/port"), std::string::npos);
  EXPECT_NE(refusal({}, {"GRAFT__SERVER__THREADS=0"}).find("/server/threads"), std::string::npos);
  EXPECT_NE(refusal({"model.retries=lots"}, {}).find("/model/retries"), std::string::npos);
}

TEST(ConfigOverrides, UnknownOrMalformedNamesAreRefused) {
  EXPECT_NE(refusal({"server.hots=0.0.0.0"}, {}).find("no setting 'server.hots'"),
            std::string::npos);
  EXPECT_NE(refusal({}, {"GRAFT__MODEL__BASEURL=x"}).find("GRAFT__MODEL__BASEURL"),
            std::string::npos);
  EXPECT_NE(refusal({"server.port"}, {}).find("expected section.key=VALUE"), std::string::npos);
  EXPECT_NE(refusal({"server..port=1"}, {}).find("empty part"), std::string::npos);
  EXPECT_NE(refusal({}, {"GRAFT__=1"}).find("empty part"), std::string::npos);
  EXPECT_NE(refusal({"server.port.x=1"}, {}).find("no setting"), std::string::npos);
}

TEST(ConfigOverrides, PrintMasksSecretsButNotTheirVariableNames) {
  json document = {{"model", {{"api_key", "sk-123"}, {"api_key_env", "GRAFT_MODEL_API_KEY"}}},
                   {"server", {{"api_keys", json::array({"a", "b"})}, {"port", 1}}},
                   {"synonyms", {{"keyboard key", "key"}}}};
  const json printed = masked_for_print(document);
  EXPECT_EQ(printed["model"]["api_key"], "***");
  EXPECT_EQ(printed["model"]["api_key_env"], "GRAFT_MODEL_API_KEY");
  EXPECT_EQ(printed["server"]["api_keys"], "***");
  EXPECT_EQ(printed["server"]["port"], 1);
  EXPECT_EQ(printed["synonyms"]["keyboard key"], "key");
}

// The real binary: --print-config shows the environment's override; a bad
// override stops start-up with exit code 2 and names the variable.
TEST(ConfigOverridesBinary, PrintConfigAndExitCodes) {
  setenv("GRAFT__MODEL__BASE_URL", "http://vllm:8000/v1", 1);
  FILE* out = popen(GRAFT_SERVER_BINARY " --print-config --set server.port=1234", "r");
  ASSERT_NE(out, nullptr);
  std::string text;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, out)) text.append(buffer, n);
  EXPECT_EQ(pclose(out), 0);
  const json printed = json::parse(text);
  EXPECT_EQ(printed["model"]["base_url"], "http://vllm:8000/v1");
  EXPECT_EQ(printed["server"]["port"], 1234);

  setenv("GRAFT__SERVER__HOTS", "0.0.0.0", 1);
  std::string log;
  EXPECT_EQ(testing::run_to_exit({GRAFT_SERVER_BINARY, "--port", "0"}, log, 30), 2);
  EXPECT_NE(log.find("GRAFT__SERVER__HOTS"), std::string::npos) << log;
  unsetenv("GRAFT__SERVER__HOTS");
  unsetenv("GRAFT__MODEL__BASE_URL");
}

}  // namespace
}  // namespace graft::server
