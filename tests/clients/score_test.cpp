// `graft score`: the real CLI scoring real prediction files offline, in
// ScanQA's own prediction format and as JSON lines, and refusing bad files.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_run.h"
#include "temp_dir.h"

namespace graft::testing {
namespace {

const std::string kFixtures = GRAFT_CLI_FIXTURES;

CliResult graft_score(std::vector<std::string> args) { return run_graft("score", std::move(args)); }

// apartment-0 "Silver." -> "silver": exact (EM 1, F 1); apartment-1 "on the
// desk" vs "on desk": F = 2 (2/3)(1) / (5/3) = 0.8; apartment-2 has no
// prediction (0, 0); apartment-3 "laptop": exact. EM@1 = 2/4 = 50,
// F = 2.8 / 4 = 70. apartment-9 asks nothing: unmatched.
TEST(GraftScore, ScanqaPredictionsInScanqasFormat) {
  const TempDir temp("graft-score");
  const CliResult run = graft_score({"--benchmark", "scanqa", "--output", (temp / "scores.json").string(),
                               kFixtures + "/scanqa_apartment_predictions.json", kFixtures + "/scanqa_apartment.json"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("EM@1                        50.00"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("METEOR (exact+stem)"), std::string::npos);
  const auto scores = read_json_file(temp / "scores.json");
  EXPECT_EQ(scores["benchmark"], "scanqa");
  EXPECT_EQ(scores["questions"], 4);
  EXPECT_EQ(scores["missing"], 1);
  EXPECT_EQ(scores["unmatched"], 1);
  EXPECT_NEAR(scores["scores"]["EM@1"].get<double>(), 50.0, 1e-9);
  EXPECT_NEAR(scores["scores"]["F-value"].get<double>(), 70.0, 1e-9);
  EXPECT_NEAR(scores["scores"]["classes"]["Place"]["F-value"].get<double>(), 80.0, 1e-9);
  EXPECT_EQ(scores["scores"]["METEOR_stages"], "exact+stem");
  EXPECT_NE(scores["notes"]["METEOR"].get<std::string>().find("METEOR 1.5"), std::string::npos);
}

// Counting 5 for 5: MRA 1; size 250 for 200 (25 % off, theta <= 0.75): 0.6;
// direction B for A: 0. Overall (1 + 0.6 + 0) / 3 = 0.5333.
TEST(GraftScore, VsibenchJsonLinesWithLmmsEvalKeys) {
  const TempDir temp("graft-score");
  const CliResult run = graft_score({"--benchmark", "vsibench", "--output", (temp / "scores.json").string(),
                               kFixtures + "/vsibench_apartment_predictions.jsonl",
                               kFixtures + "/vsibench_apartment.json"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("object_size_estimation                   1    60.0"), std::string::npos) << run.out;
  const auto scores = read_json_file(temp / "scores.json");
  const auto& fraction = scores["results"]["vsibench"];
  EXPECT_DOUBLE_EQ(fraction["object_counting_mra"].get<double>(), 1.0);
  EXPECT_NEAR(fraction["object_size_estimation_mra"].get<double>(), 0.6, 1e-12);
  EXPECT_DOUBLE_EQ(fraction["object_rel_direction_accuracy"].get<double>(), 0.0);
  EXPECT_NEAR(fraction["vsibench_overall"].get<double>(), 1.6 / 3, 1e-12);
  EXPECT_NEAR(scores["results_percent"]["vsibench"]["vsibench_overall"].get<double>(), 160.0 / 3, 1e-9);
  EXPECT_EQ(scores["missing"], 0);
}

TEST(GraftScore, DefaultOutputSitsNextToThePredictions) {
  const TempDir temp("graft-score");
  std::filesystem::copy_file(kFixtures + "/scanqa_apartment_predictions.json", temp / "pred.json");
  const CliResult run = graft_score({"--benchmark", "scanqa", (temp / "pred.json").string(),
                               kFixtures + "/scanqa_apartment.json"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(std::filesystem::exists(temp / "pred.json.scores.json"));
}

TEST(GraftScore, BadFilesNameTheFileAndTheValue) {
  const TempDir temp("graft-score");
  std::ofstream(temp / "gold.json") << R"([{"question_id": "q", "scene_id": "s", "question": "What?", "answers": "x"}])";
  CliResult run = graft_score({"--benchmark", "scanqa", kFixtures + "/scanqa_apartment_predictions.json",
                         (temp / "gold.json").string()});
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("gold.json: /0/answers"), std::string::npos) << run.err;

  std::ofstream(temp / "test_split.json") << R"([{"question_id": "q", "scene_id": "s", "question": "What?"}])";
  run = graft_score({"--benchmark", "scanqa", kFixtures + "/scanqa_apartment_predictions.json",
                     (temp / "test_split.json").string()});
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("has no answers"), std::string::npos) << run.err;

  std::ofstream(temp / "broken.jsonl") << "{\"question_id\": \"q\", \"answer\": \"a\"}\n{\"question_id\": \n";
  run = graft_score({"--benchmark", "scanqa", (temp / "broken.jsonl").string(), kFixtures + "/scanqa_apartment.json"});
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("broken.jsonl:2"), std::string::npos) << run.err;
}

TEST(GraftScore, UsageErrors) {
  EXPECT_EQ(graft_score({"pred.json", "gold.json"}).status, 2);
  EXPECT_EQ(graft_score({"--benchmark", "scanqa", "pred.json"}).status, 2);
  EXPECT_EQ(graft_score({"--benchmark", "coco", "pred.json", "gold.json"}).status, 2);
}

}  // namespace
}  // namespace graft::testing
