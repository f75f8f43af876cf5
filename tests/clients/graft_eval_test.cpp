// `graft eval` with the rules backbone over every shared VSI-Bench question,
// through the real server: the per-task table and the JSON report.
#include <gtest/gtest.h>

#include <algorithm>
#include <sys/wait.h>

#include <filesystem>
#include <thread>
#include <fstream>
#include <httplib.h>
#include <memory>
#include <nlohmann/json.hpp>

#include "server_process.h"
#include "shared_data.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using graft::testing::ServerProcess;

namespace {

const fs::path kData = graft::testing::vsibench_dir();

// The real server on a loopback port with these scene paths.
std::unique_ptr<ServerProcess> started_server(const std::vector<std::string>& scenes, const fs::path& log) {
  std::vector<std::string> args = {GRAFT_SERVER_BINARY, "--config", GRAFT_CONFIG_FILE, "--port", "0", "--scenes"};
  args.insert(args.end(), scenes.begin(), scenes.end());
  return std::make_unique<ServerProcess>(args, log);
}

// True once the server has loaded its scenes (GET /ready is 200), within 30 s.
bool wait_ready(httplib::Client& client) {
  for (int i = 0; i < 600; ++i) {
    auto res = client.Get("/ready");
    if (res && res->status == 200) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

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
  auto server_process = started_server({(kData / "meta").string()}, dir / "server.log");
  ServerProcess& server = *server_process;
  httplib::Client client("127.0.0.1", server.port());
  ASSERT_TRUE(wait_ready(client)) << server.log();

  std::string command = std::string(GRAFT_CLI_BINARY) + " eval --server http://127.0.0.1:" +
                        std::to_string(server.port()) + " --report " + (dir / "report.json").string() +
                        " --output " + (dir / "run").string() + " --output-format lmms-eval";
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
  EXPECT_EQ(report["scoring"]["name"], "vsibench");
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
  // Coverage and precision: what the backbone answers it gets right.
  for (const auto& t : report["tasks"]) {
    const std::string task = t["task"];
    const bool answerable = task != "route_planning" && task != "obj_appearance_order";
    EXPECT_DOUBLE_EQ(t["coverage"].get<double>(), answerable ? 100.0 : 0.0) << task;
    if (answerable) EXPECT_GE(t["precision"].get<double>(), task == "object_abs_distance" ? 95.0 : 100.0) << task;
    else EXPECT_TRUE(t["precision"].is_null()) << task;
  }
  EXPECT_NE(table.find("precision"), std::string::npos);
  // The phrases no scene class matched are listed (the route's absent column).
  EXPECT_GE(report["unresolved_phrases"].value("column", 0), 1) << report["unresolved_phrases"].dump();
  EXPECT_NE(table.find("unresolved phrases"), std::string::npos);

  // The same run in lmms-eval's files: its folder per model, its date-stamped
  // names, one sample line per question carrying the dataset's columns.
  std::ifstream graft_results(dir / "run" / "results.json");
  EXPECT_EQ(nlohmann::json::parse(graft_results)["scoring"]["name"], "vsibench");
  fs::path lmms_results, lmms_samples;
  for (const auto& entry : fs::directory_iterator(dir / "run" / "graft_graft_rules")) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 13 && name.substr(name.size() - 13) == "_results.json") lmms_results = entry.path();
    if (name.find("_samples_vsibench.jsonl") != std::string::npos) lmms_samples = entry.path();
  }
  ASSERT_FALSE(lmms_results.empty());
  ASSERT_FALSE(lmms_samples.empty());
  std::ifstream results_in(lmms_results);
  const auto results = nlohmann::json::parse(results_in);
  EXPECT_EQ(results["n-samples"]["vsibench"]["effective"], 291);
  EXPECT_EQ(results["results"]["vsibench"]["object_counting_mra,none"].get<double>(), 1.0);
  std::ifstream samples_in(lmms_samples);
  int lines = 0;
  for (std::string line; std::getline(samples_in, line); ++lines) {
    const auto doc = nlohmann::json::parse(line)["vsibench_overall"];
    EXPECT_FALSE(doc["dataset"].get<std::string>().empty());
    EXPECT_TRUE(doc.contains("id") && doc.contains("scene_name") && doc.contains("prediction"));
  }
  EXPECT_EQ(lines, 291);
}

// Appearance-order and route questions on scenes whose frames were imported:
// the sample apartment exported by graft-scenegen as a manifest (VSI-Bench
// meta + ScanNet frames) and as a Matterport3D house. The ground truth is
// the native scene's own answer, so `graft eval` must score 100 on both. The
// exports carry no visible-frame sets (the server computes them with the
// ego gate), so the native scene answers from a copy without its rendered
// sets too ("apartment_gate").
TEST(GraftEval, AppearanceOrderAndRouteOnImportedFrames) {
  const graft::testing::TempDir temp("graft-eval-frames");
  const fs::path& dir = temp.path();
  std::string out, err;
  ASSERT_EQ(graft::testing::run_to_exit({GRAFT_SCENEGEN_BINARY, "--out", (dir / "apt").string(), "--export",
                                         (dir / "exp").string()},
                                        out, err, 240),
            0)
      << err;
  std::ifstream native_in(dir / "apt" / "scene.json");
  nlohmann::json gate = nlohmann::json::parse(native_in);
  gate["scene_id"] = "apartment_gate";
  for (auto& object : gate["objects"]) object.erase("visible_frames");
  fs::create_directories(dir / "gate");
  std::ofstream(dir / "gate" / "scene.json") << gate.dump();
  auto server_process = started_server({(dir / "gate").string(), (dir / "exp" / "apartment_manifest.json").string(),
                                        (dir / "exp" / "apartment_mp3d.house").string()},
                                       dir / "server.log");
  ServerProcess& server = *server_process;
  httplib::Client client("127.0.0.1", server.port());
  ASSERT_TRUE(wait_ready(client)) << server.log();

  // Options for an appearance-order question: the native order and three
  // other orders, the native one at option `letter`.
  const auto appearance_options = [&](const std::vector<std::string>& classes, int letter) {
    auto res = client.Post("/v1/scenes/apartment_gate/appearance-order",
                           nlohmann::json{{"classes", classes}}.dump(), "application/json");
    EXPECT_TRUE(res && res->status == 200);
    std::vector<std::string> order = nlohmann::json::parse(res->body)["order"];
    std::vector<std::vector<std::string>> lists = {order, {order.rbegin(), order.rend()}};
    for (int shift = 1; lists.size() < 4; ++shift) {
      std::vector<std::string> rotated = order;
      std::rotate(rotated.begin(), rotated.begin() + shift, rotated.end());
      lists.push_back(rotated);
    }
    std::swap(lists[0], lists[letter]);
    nlohmann::json options = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
      std::string text = std::string(1, static_cast<char>('A' + i)) + ".";
      for (size_t k = 0; k < lists[i].size(); ++k) text += (k ? ", " : " ") + lists[i][k];
      options.push_back(text);
    }
    return options;
  };
  const std::string route_note =
      " You will perform the following actions (Note: for each [please fill in], choose either 'turn back,' "
      "'turn left,' or 'turn right.'): ";
  const nlohmann::json turns = {"A. Turn Left, Turn Left", "B. Turn Back, Turn Right", "C. Turn Right, Turn Right",
                                "D. Turn Left, Turn Right"};
  const std::vector<std::pair<std::string, nlohmann::json>> asked = {
      {"What will be the first-time appearance order of the following categories in the video: bed, sofa, "
       "toilet, stove?",
       appearance_options({"bed", "sofa", "toilet", "stove"}, 2)},
      {"What will be the first-time appearance order of the following categories in the video: wardrobe, shoe rack, "
       "bathtub, refrigerator?",
       appearance_options({"wardrobe", "shoe rack", "bathtub", "refrigerator"}, 1)},
      {"You are a robot beginning at the sofa and facing the tv. You want to navigate to the bed." + route_note +
           "1. [please fill in] 2. Go forward until the refrigerator. 3. [please fill in] 4. Go forward until the "
           "bed. You have reached the final destination.",
       turns},
      {"You are a robot beginning at the bed and facing the wardrobe. You want to navigate to the toilet." +
           route_note + "1. [please fill in] 2. Go forward until the desk. 3. [please fill in] 4. Go forward until "
           "the toilet. You have reached the final destination.",
       turns}};
  nlohmann::json questions = nlohmann::json::array();
  for (const auto& [question, options] : asked) {
    const nlohmann::json body = {{"scene_id", "apartment_gate"}, {"question", question}, {"options", options},
                                 {"backbone", "rules"}};
    auto res = client.Post("/v1/answer", body.dump(), "application/json");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const auto answer = nlohmann::json::parse(res->body)["answer"];
    ASSERT_TRUE(answer.is_string()) << "the native scene answers " << question << ": " << res->body;
    const std::string type = question.rfind("What", 0) == 0 ? "obj_appearance_order" : "route_planning";
    for (const char* scene : {"apartment_scannet", "apartment_mp3d"}) {
      questions.push_back({{"scene_name", scene}, {"question", question}, {"question_type", type},
                           {"options", options}, {"ground_truth", answer}});
    }
  }
  std::ofstream(dir / "questions.json") << nlohmann::json{{"questions", questions}}.dump();
  const std::string command = std::string(GRAFT_CLI_BINARY) + " eval --server http://127.0.0.1:" +
                              std::to_string(server.port()) + " --report " + (dir / "report.json").string() + " " +
                              (dir / "questions.json").string() + " > " + (dir / "table.txt").string() + " 2> " +
                              (dir / "progress.txt").string();
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream report_in(dir / "report.json");
  const auto report = nlohmann::json::parse(report_in);
  EXPECT_EQ(report["questions"], 8);
  EXPECT_EQ(report["errors"], 0) << report.dump(1);
  EXPECT_EQ(report["needs_model"], 0) << report.dump(1);
  EXPECT_DOUBLE_EQ(task_score(report, "obj_appearance_order"), 100.0);
  EXPECT_DOUBLE_EQ(task_score(report, "route_planning"), 100.0);
}

}  // namespace
