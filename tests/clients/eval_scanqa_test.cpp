// `graft eval` as the real CLI: ScanQA-format questions over the bundled sample
// apartment through the real server and the project's mock model, the video
// baseline, resuming from the samples file, and back-pressure (429 / 503 with
// Retry-After) from a stand-in server.
#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.h"
#include "fixtures.h"
#include "http_helpers.h"
#include "mock_process.h"
#include "server_process.h"
#include "temp_dir.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kQuestions = std::string(GRAFT_CLI_FIXTURES) + "/scanqa_apartment.json";
const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";

CliResult graft_eval(std::vector<std::string> args) { return run_graft("eval", std::move(args)); }

std::map<std::string, json> samples(const fs::path& file) {
  std::map<std::string, json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const json sample = json::parse(line);
    out[sample["question_id"].get<std::string>()] = sample;
  }
  return out;
}

class EvalScanqa : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = new TempDir("graft-eval-scanqa");
    mock_ = new mock_model::MockProcess();
    write_config(*temp_ / "graft.json", {{"model", {{"base_url", mock_->base_url()}, {"model", "mock-vlm"}}}});
    server_ = new ServerProcess({GRAFT_SERVER_BINARY, "--config", (*temp_ / "graft.json").string(), "--scenes",
                                 kSampleScene, "--port", "0"},
                                *temp_ / "server.log");
    url_ = new std::string("http://127.0.0.1:" + std::to_string(server_->port()));
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete mock_;
    delete url_;
    delete temp_;
  }
  void SetUp() override { mock_->reset(); }

  static TempDir* temp_;
  static mock_model::MockProcess* mock_;
  static ServerProcess* server_;
  static std::string* url_;
};

TempDir* EvalScanqa::temp_ = nullptr;
mock_model::MockProcess* EvalScanqa::mock_ = nullptr;
ServerProcess* EvalScanqa::server_ = nullptr;
std::string* EvalScanqa::url_ = nullptr;

// Every question goes to the model, which says "Silver." to all. Under ScanQA's
// scorer that is no answer as given (Top1 EM 0); normalised it is "silver",
// right for the refrigerator's colour only: EM-R = 1/4.
TEST_F(EvalScanqa, ModelBackboneReadsTwoRetrievedFramesPerQuestion) {
  mock_->set_default({{"text", "Silver."}});
  const TempDir out("graft-eval-out");
  const CliResult run = graft_eval({"--server", *url_, "--benchmark", "scanqa", "--backbone", "mllm",
                                    "--concurrency", "4", "--output", out.path().string(), kQuestions});
  ASSERT_EQ(run.status, 0) << run.err << run.out;
  EXPECT_NE(run.err.find("q/s"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("ETA"), std::string::npos) << run.err;

  const auto lines = samples(out / "samples_scanqa.jsonl");
  ASSERT_EQ(lines.size(), 4u);
  const json& fridge = lines.at("apartment-0");
  EXPECT_EQ(fridge["prediction"], "Silver.");
  EXPECT_EQ(fridge["answer_top10"], json({"Silver."}));
  EXPECT_EQ(fridge["score"], 0.0);
  EXPECT_EQ(fridge["em_r"], 1.0);
  EXPECT_EQ(fridge["scoring"], "scanqa v1");
  EXPECT_EQ(fridge["family"], "visual_attribute");
  EXPECT_EQ(fridge["module"], "ego");
  // At most k = 2 frames (Table A1), and the model saw the ones the evidence lists.
  const int fridge_images = fridge["evidence"]["images"];
  EXPECT_GE(fridge_images, 1);
  EXPECT_LE(fridge_images, 2);
  EXPECT_EQ(fridge["question_class"], "Color");
  EXPECT_TRUE(fridge["timings_ms"].contains("client"));
  const json& desk = lines.at("apartment-3");
  EXPECT_EQ(desk["family"], "object_query");
  EXPECT_EQ(desk["module"], "ego");
  EXPECT_EQ(desk["answers"], json({"laptop", "black laptop"}));
  EXPECT_EQ(desk["score"], 0.0);
  EXPECT_EQ(desk["evidence"]["images"], 2);
  for (const auto& request : mock_->chat_requests()) {
    const std::string body = request["body"].dump();
    if (body.find("What is on the desk?") != std::string::npos) {
      EXPECT_EQ(request["image_count"], 2);
    }
    if (body.find("What color is the refrigerator?") != std::string::npos) {
      EXPECT_EQ(request["image_count"], fridge_images);
    }
  }

  const json results = read_json_file(out / "results.json");
  EXPECT_DOUBLE_EQ(results["results"]["scanqa"]["Top1 (EM),none"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(results["results"]["scanqa"]["EM-R,none"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(results["results_percent"]["scanqa"]["EM-R,none"].get<double>(), 25.0);
  EXPECT_EQ(results["results"]["scanqa"]["METEOR_stages,none"], "exact+stem");
  EXPECT_EQ(results["scoring"]["name"], "scanqa");
  EXPECT_EQ(results["config"]["concurrency"], 4);
  EXPECT_EQ(results["config"]["perception"], "ground_truth");  // the server's scenes are annotation graphs
  EXPECT_EQ(results["n-samples"]["scanqa"]["original"], 4);
}

TEST_F(EvalScanqa, VideoBaselineSendsUniformlySampledFrames) {
  mock_->set_default({{"text", "on desk"}});
  const TempDir out("graft-eval-out");
  const CliResult run = graft_eval({"--server", *url_, "--benchmark", "scanqa", "--backbone", "mllm", "--method",
                                    "video", "--output", out.path().string(), kQuestions});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto lines = samples(out / "samples_scanqa.jsonl");
  EXPECT_EQ(lines.at("apartment-1")["module"], "video");
  EXPECT_EQ(lines.at("apartment-1")["score"], 1.0);  // "on desk" is an answer
  for (const auto& request : mock_->chat_requests()) EXPECT_EQ(request["image_count"], 8);
}

// The rules backbone answers the count from the graph (5 chairs) and says
// needs_model for the rest; a rerun on the same folder asks nothing again.
TEST_F(EvalScanqa, RulesBackboneAndResume) {
  const TempDir out("graft-eval-out");
  CliResult run = graft_eval({"--server", *url_, "--benchmark", "scanqa", "--limit", "2", "--output",
                              out.path().string(), kQuestions});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(samples(out / "samples_scanqa.jsonl").size(), 2u);

  run = graft_eval({"--server", *url_, "--benchmark", "scanqa", "--output", out.path().string(), kQuestions});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("resuming: 2 answered before"), std::string::npos) << run.err;
  const auto lines = samples(out / "samples_scanqa.jsonl");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines.at("apartment-2")["prediction"], "5");
  EXPECT_EQ(lines.at("apartment-2")["score"], 1.0);
  EXPECT_EQ(lines.at("apartment-0")["needs_model"], true);
  EXPECT_EQ(lines.at("apartment-0")["prediction"], "");
  const json results = read_json_file(out / "results.json");
  EXPECT_DOUBLE_EQ(results["results"]["scanqa"]["Top1 (EM),none"].get<double>(), 0.25);
  EXPECT_EQ(mock_->chat_requests().size(), 0u);
}

// A stand-in for a busy server: per question, a 429 with Retry-After, then a
// 503 without one, then an answer; "What is on the desk?" is refused with 422
// until `refuse` is cleared.
class BusyServer {
 public:
  BusyServer() {
    server_.Post("/v1/answer", [this](const httplib::Request& req, httplib::Response& res) {
      const json body = json::parse(req.body);
      const std::string question = body["question"];
      std::lock_guard<std::mutex> lock(mutex_);
      const int seen = ++attempts_[question];
      if (question == "What is on the desk?" && refuse_) {
        res.status = 422;
        res.set_content(R"({"error":{"code":"unprocessable","type":"unprocessable_error","message":"no"}})",
                        "application/json");
      } else if (seen == 1) {
        res.status = 429;
        res.set_header("Retry-After", "1");
        res.set_content(R"({"error":{"message":"busy"}})", "application/json");
      } else if (seen == 2) {
        res.status = 503;
        res.set_content(R"({"error":{"message":"loading"}})", "application/json");
      } else {
        res.set_content(json({{"answer", "laptop"}, {"module", "ego"}, {"family", "object_query"},
                              {"needs_model", false}, {"timings_ms", {{"total", 1.0}}}})
                            .dump(),
                        "application/json");
      }
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ~BusyServer() {
    server_.stop();
    thread_.join();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int attempts(const std::string& question) {
    std::lock_guard<std::mutex> lock(mutex_);
    return attempts_[question];
  }
  void accept_all() { refuse_ = false; }

 private:
  httplib::Server server_;
  std::thread thread_;
  int port_ = 0;
  std::mutex mutex_;
  std::map<std::string, int> attempts_;
  std::atomic<bool> refuse_{true};
};

TEST(EvalBackPressure, RetriesAfterTheWaitAndExitsNonZeroOnErrors) {
  BusyServer busy;
  const TempDir out("graft-eval-busy");
  CliResult run = graft_eval({"--server", busy.url(), "--benchmark", "scanqa", "--concurrency", "2", "--output",
                              out.path().string(), kQuestions});
  EXPECT_EQ(run.status, 1) << run.err;  // the 422
  auto lines = samples(out / "samples_scanqa.jsonl");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines.at("apartment-0")["status"], 200);
  EXPECT_EQ(lines.at("apartment-0")["attempts"], 3);
  EXPECT_EQ(lines.at("apartment-3")["status"], 422);
  EXPECT_EQ(lines.at("apartment-3")["error"], "no");
  EXPECT_EQ(busy.attempts("What is on the desk?"), 1);

  // The rerun asks only the errored question again.
  busy.accept_all();
  run = graft_eval({"--server", busy.url(), "--benchmark", "scanqa", "--output", out.path().string(), kQuestions});
  EXPECT_EQ(run.status, 0) << run.err;
  lines = samples(out / "samples_scanqa.jsonl");
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines.at("apartment-3")["prediction"], "laptop");
  EXPECT_EQ(lines.at("apartment-3")["score"], 1.0);
  EXPECT_EQ(busy.attempts("What color is the refrigerator?"), 3);
}

}  // namespace
}  // namespace graft::testing
