// `graft eval` with the rules backbone over every shared VSI-Bench question,
// through the real server: the per-task table and the JSON report.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <filesystem>
#include <thread>
#include <fstream>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server_process.h"
#include "shared_data.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using graft::testing::ServerProcess;

namespace {

const fs::path kData = graft::testing::vsibench_dir();

double task_score(const nlohmann::json& report, const std::string& task) {
  for (const auto& t : report["tasks"]) {
    if (t["task"] == task) return t["score"].get<double>();
  }
  ADD_FAILURE() << "no task " << task << " in the report";
  return -1;
}

TEST(GraftEval, RulesBackboneOnTheSharedQuestions) {
  GRAFT_REQUIRE_VSIBENCH();
  const graft::testing::TempDir temp("graft-eval");
  const fs::path& dir = temp.path();
  ServerProcess server({GRAFT_SERVER_BINARY, "--config", GRAFT_CONFIG_FILE, "--scenes", (kData / "meta").string(),
                        "--port", "0"},
                       dir / "server.log");
  httplib::Client client("127.0.0.1", server.port());
  bool ready = false;
  for (int i = 0; i < 600 && !ready; ++i) {
    auto res = client.Get("/ready");
    ready = res && res->status == 200;
    if (!ready) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(ready) << server.log();

  std::string command = std::string(GRAFT_CLI_BINARY) + " eval --server http://127.0.0.1:" +
                        std::to_string(server.port()) + " --report " + (dir / "report.json").string();
  for (const auto& entry : fs::directory_iterator(kData / "questions")) command += " " + entry.path().string();
  command += " > " + (dir / "table.txt").string() + " 2> " + (dir / "progress.txt").string();
  // Questions the server refuses (unparseable wordings) are errors: exit code 1.
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);

  std::ifstream table_in(dir / "table.txt");
  const std::string table((std::istreambuf_iterator<char>(table_in)), std::istreambuf_iterator<char>());
  std::cout << table;
  EXPECT_NE(table.find("object_counting"), std::string::npos);
  std::ifstream report_in(dir / "report.json");
  const auto report = nlohmann::json::parse(report_in);
  EXPECT_EQ(report["questions"], 291);
  EXPECT_EQ(report["answers"].size(), 291u);
  EXPECT_DOUBLE_EQ(task_score(report, "object_counting"), 100.0);
  EXPECT_DOUBLE_EQ(task_score(report, "object_size_estimation"), 100.0);
  EXPECT_DOUBLE_EQ(task_score(report, "room_size_estimation"), 100.0);
  EXPECT_DOUBLE_EQ(task_score(report, "object_rel_distance"), 100.0);
  EXPECT_DOUBLE_EQ(task_score(report, "object_rel_direction"), 100.0);
  EXPECT_GE(task_score(report, "object_abs_distance"), 95.0);
  // Honest about what it cannot answer: route landmarks absent from these
  // graphs need a model, and appearance order needs frames these scenes lack.
  EXPECT_GT(report["needs_model"].get<int>(), 0);
  EXPECT_EQ(report["errors"], 79);
}

}  // namespace
