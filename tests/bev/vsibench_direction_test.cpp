// Real data: the deterministic reading answers every VSI-Bench
// relative-direction question (hard, medium, easy) with the official letter.
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "bev_test_util.h"

namespace graft::bev {
namespace {

namespace fs = std::filesystem;

// The option text of the ground-truth letter ("C" of ["A. left", ...]).
std::string answer_text(const nlohmann::json& question) {
  const std::string letter = question.at("ground_truth");
  for (const std::string option : question.at("options"))
    if (option.rfind(letter + ".", 0) == 0) return option.substr(letter.size() + 2);
  throw std::runtime_error("no option for letter " + letter);
}

TEST(VsiBenchRelativeDirection, ReadingAnswersEveryQuestion) {
  GRAFT_REQUIRE_VSIBENCH();
  const std::map<std::string, scene::Scene> scenes = testing::load_vsibench_scenes();
  const std::regex roles(R"(standing by the (.+?) and facing the (.+?), is the (.+?) to )");
  std::map<std::string, std::pair<int, int>> score;  // variant -> (correct, asked)
  for (const auto& file : fs::directory_iterator(graft::testing::vsibench_dir() / "questions")) {
    std::ifstream in(file.path());
    const nlohmann::json document = nlohmann::json::parse(in);
    for (const nlohmann::json& q : document.at("questions")) {
      const std::string type = q.at("question_type");
      if (type.rfind("object_rel_direction_", 0) != 0) continue;
      const std::string variant = type.substr(std::string("object_rel_direction_").size());
      const std::string text = q.at("question");
      std::smatch m;
      ASSERT_TRUE(std::regex_search(text, m, roles)) << text;
      const auto scene = scenes.find(q.at("scene_name"));
      ASSERT_NE(scene, scenes.end()) << q.at("scene_name");

      const RelativeDirectionRequest request = testing::direction_request(m[1], m[2], m[3]);
      const RelativeDirectionResult r = render_relative_direction(scene->second, request, CanvasLimits{});
      const std::string answer = variant == "hard"     ? r.reading.hard
                                 : variant == "medium" ? r.reading.medium
                                                       : r.reading.easy;
      ++score[variant].second;
      if (answer == answer_text(q)) ++score[variant].first;
      else ADD_FAILURE() << scene->first << ": " << text << "\n  read " << answer << " at "
                         << r.reading.angle_deg << " deg, expected " << answer_text(q);
    }
  }
  for (const char* variant : {"hard", "medium", "easy"}) {
    EXPECT_GT(score[variant].second, 0) << "no " << variant << " questions found";
    std::cout << "[ relative direction " << variant << " ] " << score[variant].first << "/"
              << score[variant].second << " correct\n";
  }
}

}  // namespace
}  // namespace graft::bev
