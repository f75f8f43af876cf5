// The rules backbone on every real VSI-Bench question in the shared data, scored
// with the official metric (skipped when the shared data is absent, failed
// under CI=true: see shared_data.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "answer/answer.h"
#include "metrics/metrics.h"
#include "shared_data.h"
#include "wire/wire.h"

namespace fs = std::filesystem;

namespace {

const fs::path kData = graft::testing::vsibench_dir();

TEST(VsiBenchRules, ReachesTheBenchmarkTargets) {
  GRAFT_REQUIRE_VSIBENCH();
  const auto store = graft::scene::SceneStore::load({kData / "meta"}, {});
  const graft::answer::Orchestrator orchestrator({}, nullptr, nullptr);
  graft::metrics::Scoreboard board;
  std::map<std::string, int> needs_model, errors;
  for (const auto& entry : fs::directory_iterator(kData / "questions")) {
    std::ifstream in(entry.path());
    const auto file = nlohmann::json::parse(in);
    for (const auto& q : file["questions"]) {
      const std::string type = q["question_type"];
      graft::answer::AnswerRequest request;
      request.question = q["question"];
      if (q.contains("options")) request.options = q["options"].get<std::vector<std::string>>();
      std::string prediction;
      try {
        const auto& scene = *store->get(q["scene_name"]);
        const auto result = graft::wire::to_json(scene, orchestrator.answer(scene, request), false);
        if (result["needs_model"].get<bool>()) ++needs_model[type];
        if (!result["answer"].is_null()) {
          prediction = result["answer"].is_string() ? result["answer"].get<std::string>() : result["answer"].dump();
        }
      } catch (const graft::Error& e) {
        ++errors[type];
        // Only appearance order may fail here: these scenes have no frames.
        EXPECT_EQ(type, "obj_appearance_order") << q["question"] << ": " << e.what();
      }
      board.add_answer(type, prediction, q["ground_truth"]);
    }
  }
  std::cout << board.table();
  for (const auto& [type, n] : needs_model) std::cout << type << ": " << n << " need a model\n";
  for (const auto& [type, n] : errors) std::cout << type << ": " << n << " errors\n";
  // Each task's score, and how many of the shared set's questions it holds.
  auto task = [&](const char* name, int questions) {
    const auto t = board.task(name);
    if (!t) {
      ADD_FAILURE() << "no " << name << " questions were scored";
      return -1.0;
    }
    EXPECT_EQ(t->questions, questions) << name;
    return t->score;
  };
  EXPECT_DOUBLE_EQ(task("object_counting", 24), 100.0);
  EXPECT_DOUBLE_EQ(task("object_size_estimation", 37), 100.0);
  EXPECT_DOUBLE_EQ(task("room_size_estimation", 5), 100.0);
  EXPECT_DOUBLE_EQ(task("object_rel_distance", 56), 100.0);
  EXPECT_DOUBLE_EQ(task("object_rel_direction", 23 + 20 + 9), 100.0);
  EXPECT_GE(task("object_abs_distance", 34), 95.0);
  // Route landmarks absent from these graphs need a model; appearance order
  // needs frames the VSI-Bench meta lacks, so all 79 such questions fail.
  EXPECT_EQ(needs_model["route_planning"], 4);
  EXPECT_EQ(errors, (std::map<std::string, int>{{"obj_appearance_order", 79}}));
}

}  // namespace
