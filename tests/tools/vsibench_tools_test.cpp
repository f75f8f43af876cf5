// Real data: every counting, object-size, room-size and absolute-distance
// question of the shared VSI-Bench set, answered by the tools over the imported
// scene and scored with the benchmark's metric.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "metrics/metrics.h"
#include "shared_data.h"
#include "tools/tools.h"

namespace graft::tools {
namespace {

namespace fs = std::filesystem;

const fs::path kVsiBench = graft::testing::vsibench_dir();

// Only these four templates are answered here; the real question parser lives
// in core/query. Each regex captures the class names of its template.
struct Template {
  const char* question_type;
  std::regex pattern;
};

const std::vector<Template>& templates() {
  static const std::vector<Template> list = {
      {"object_counting", std::regex(R"(^How many (.+)\(s\) are in this room\?)")},
      {"object_size_estimation",
       std::regex(R"(longest dimension \(length, width, or height\) of the (.+), measured in centimeters)")},
      {"room_size_estimation", std::regex(R"(^What is the size of this room \(in square meters\)\?)")},
      {"object_abs_distance", std::regex(R"(distance between the (.+) and the (.+) \(in meters\)\?)")},
  };
  return list;
}

std::string number_text(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

// The tool's answer in the benchmark's unit, as text for the scorer.
std::string answer(const scene::Scene& scene, const std::string& type, const std::smatch& m) {
  if (type == "object_counting") return std::to_string(count(scene, m[1].str()).classes.at(0).count);
  if (type == "object_size_estimation") return number_text(100.0 * size(scene, m[1].str()).longest);
  if (type == "room_size_estimation") return number_text(room(scene, std::nullopt).total_floor_area);
  return number_text(distance(scene, m[1].str(), m[2].str()).distance);
}

TEST(VsiBenchTools, MetricQuestionsScoreAsRequired) {
  GRAFT_REQUIRE_VSIBENCH();
  const auto vocabulary =
      std::make_shared<const scene::ClassVocabulary>(scene::ClassVocabulary::with_default_synonyms());
  std::map<std::string, scene::Scene> scenes;
  for (const auto& entry : fs::directory_iterator(kVsiBench / "meta")) {
    for (scene::Scene& s : scene::load_scene_file(entry.path())) {
      s = graft::scene::with_vocabulary(s, vocabulary);
      scenes.emplace(s.id(), std::move(s));
    }
  }
  ASSERT_EQ(scenes.size(), 288u);

  metrics::Scoreboard board;
  std::map<std::string, int> answered;  // question_type -> questions answered
  for (const auto& entry : fs::directory_iterator(kVsiBench / "questions")) {
    std::ifstream in(entry.path());
    const nlohmann::json file = nlohmann::json::parse(in);
    for (const nlohmann::json& q : file.at("questions")) {
      const std::string type = q.at("question_type");
      const std::string text = q.at("question");
      for (const Template& t : templates()) {
        if (type != t.question_type) continue;
        std::smatch m;
        ASSERT_TRUE(std::regex_search(text, m, t.pattern)) << "template did not match: " << text;
        const std::string scene_id = q.at("scene_name");
        ASSERT_TRUE(scenes.count(scene_id)) << scene_id;
        const std::string predicted = answer(scenes.at(scene_id), type, m);
        const std::string truth = q.at("ground_truth");
        const double score = board.add_answer(type, predicted, truth);
        ++answered[type];
        if (score < 1.0) {
          std::cout << "  " << scene_id << " " << type << ": '" << text << "' -> " << predicted
                    << " (truth " << truth << ", MRA " << score << ")\n";
        }
      }
    }
  }
  std::cout << board.table();
  // The shared set, counted by question_type in its five question files.
  const std::map<std::string, int> shared_set = {{"object_abs_distance", 34},
                                                 {"object_counting", 24},
                                                 {"object_size_estimation", 37},
                                                 {"room_size_estimation", 5}};
  EXPECT_EQ(answered, shared_set);

  auto score_of = [&](const char* task) {
    const auto t = board.task(task);
    return t ? t->score : -1.0;
  };
  EXPECT_DOUBLE_EQ(score_of("object_counting"), 100.0);
  EXPECT_DOUBLE_EQ(score_of("object_size_estimation"), 100.0);
  EXPECT_DOUBLE_EQ(score_of("room_size_estimation"), 100.0);
  EXPECT_GE(score_of("object_abs_distance"), 95.0);
}

}  // namespace
}  // namespace graft::tools
