// The rules backbone on every real VSI-Bench question in the shared data, scored
// with the official metric (skipped when the shared data is absent).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "answer/answer.h"
#include "metrics/metrics.h"

namespace fs = std::filesystem;

namespace {

const fs::path kData = fs::path(GRAFT_SHARED_DIR) / "data" / "vsibench";

TEST(VsiBenchRules, ReachesTheBenchmarkTargets) {
  if (!fs::is_directory(kData / "questions") || !fs::is_directory(kData / "meta")) {
    GTEST_SKIP() << "VSI-Bench data not found under " << kData;
  }
  const auto store = graft::scene::SceneStore::load({kData / "meta"}, {});
  const graft::answer::Orchestrator orchestrator({}, nullptr);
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
        const auto result = orchestrator.answer(*store->get(q["scene_name"]), request);
        if (result.needs_model) ++needs_model[type];
        if (!result.answer.is_null()) {
          prediction = result.answer.is_string() ? result.answer.get<std::string>() : result.answer.dump();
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
  EXPECT_DOUBLE_EQ(board.task("object_counting")->score, 100.0);
  EXPECT_DOUBLE_EQ(board.task("object_size_estimation")->score, 100.0);
  EXPECT_DOUBLE_EQ(board.task("room_size_estimation")->score, 100.0);
  EXPECT_DOUBLE_EQ(board.task("object_rel_distance")->score, 100.0);
  EXPECT_DOUBLE_EQ(board.task("object_rel_direction")->score, 100.0);
  EXPECT_GE(board.task("object_abs_distance")->score, 95.0);
}

}  // namespace
