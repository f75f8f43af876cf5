// The inspector page and the spec served by the real graft-server binary:
// GET / in headless Chromium, driven by puppeteer-core (openapi/
// inspector_check.mjs: a BEV render, a ranking, a question and an error, the
// DOM checked, screenshots saved under the build's test-output folder), and
// the embedded files byte for byte. Without Chromium or the pinned node
// packages the browser test skips, and fails under CI=true.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "fixtures.h"
#include "http_helpers.h"
#include "node_tooling.h"
#include "server_process.h"

namespace graft::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kOpenApiDir = GRAFT_OPENAPI_DIR;
const fs::path kInspectorDir = GRAFT_INSPECTOR_DIR;
const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";
const char* kChromium = "/usr/bin/chromium";

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class InspectorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_temp_dir("inspector");
    server_ = start_ready_server(GRAFT_CONFIG_FILE, kSampleScene, dir_);
  }
  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(InspectorTest, ThePageWorksInARealBrowser) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "puppeteer-core");
  if (!fs::exists(kChromium)) {
    if (running_in_ci()) FAIL() << "CI=true but " << kChromium << " is missing (apt-get install chromium)";
    GTEST_SKIP() << kChromium << " is missing (apt-get install chromium)";
  }
  std::string output;
  const int status = run_node((kOpenApiDir / "inspector_check.mjs").string() + " http://127.0.0.1:" +
                                  std::to_string(server_->port()) + " " + kChromium + " " + GRAFT_TEST_OUTPUT_DIR,
                              output);
  EXPECT_EQ(status, 0) << output << "\nserver log:\n" << server_->log();
  EXPECT_NE(output.find("inspector check passed"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(fs::path(GRAFT_TEST_OUTPUT_DIR) / "inspector-bev.png"));
}

TEST_F(InspectorTest, TheEmbeddedFilesAreServedAsBuilt) {
  httplib::Client client("127.0.0.1", server_->port());
  const struct {
    const char* url;
    fs::path file;
    const char* type;
  } files[] = {{"/", kInspectorDir / "index.html", "text/html; charset=utf-8"},
               {"/inspector/inspector.js", kInspectorDir / "inspector.js", "text/javascript; charset=utf-8"},
               {"/inspector/inspector.css", kInspectorDir / "inspector.css", "text/css; charset=utf-8"},
               {"/openapi.yaml", kOpenApiDir / "openapi.yaml", "application/yaml"}};
  for (const auto& f : files) {
    const auto reply = client.Get(f.url);
    ASSERT_TRUE(reply) << f.url;
    EXPECT_EQ(reply->status, 200) << f.url;
    EXPECT_EQ(reply->get_header_value("Content-Type"), f.type) << f.url;
    EXPECT_EQ(reply->body, file_text(f.file)) << f.url << " differs from " << f.file;
    EXPECT_NE(reply->get_header_value("Content-Security-Policy").find("default-src 'self'"), std::string::npos);
  }
  const Reply post = to_reply(client.Post("/", "{}", "application/json"));
  EXPECT_EQ(post.status, 405);
  EXPECT_EQ(post.allow, "GET, OPTIONS");
  expect_error(get(client, "/inspector/nothing.js"), 404, "not_found_error", "no route");
}

// With inbound API keys the page and the spec are still served (the page asks
// for the key its API calls send); the API itself is not.
TEST(InspectorKeys, ThePageNeedsNoKeyAndTheApiStillDoes) {
  const fs::path dir = make_temp_dir("inspector_keys");
  const auto server = start_ready_server(write_keyed_config(dir, "inspector-test-key"), kSampleScene, dir);
  httplib::Client client("127.0.0.1", server->port());
  for (const char* url : {"/", "/inspector/inspector.js", "/inspector/inspector.css", "/openapi.yaml"}) {
    EXPECT_EQ(get(client, url).status, 200) << url;
  }
  expect_error(get(client, "/v1/scenes"), 401, "authentication_error", "API key");
}

}  // namespace
}  // namespace graft::testing
