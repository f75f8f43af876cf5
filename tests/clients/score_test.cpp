// `graft score`: the real CLI scoring real prediction files offline, in
// ScanQA's own prediction format and as JSON lines, and refusing bad files.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_run.h"
#include "temp_dir.h"

namespace graft::testing {
namespace {

using nlohmann::json;

const std::string kFixtures = GRAFT_CLI_FIXTURES;

CliResult graft_score(std::vector<std::string> args) { return run_graft("score", std::move(args)); }

// Under ScanQA's score.py (the answers as given): apartment-0 "Silver." is no
// answer (Top1 0, F 0) but its second answer "gray" is (Top10 1), and it is
// "silver" normalised (EM-R 1); apartment-1 "on the desk" vs "on desk":
// F = 2 (2/3)(1) / (5/3) = 0.8; apartment-2 has no prediction (0);
// apartment-3 "laptop": exact. Top1 = 1/4, Top10 = 2/4, EM-R = 2/4,
// F = 1.8 / 4 = 45. apartment-9 asks nothing: unmatched.
TEST(GraftScore, ScanqaPredictionsInScanqasFormat) {
  const TempDir temp("graft-score");
  const CliResult run = graft_score({"--benchmark", "scanqa", "--output", (temp / "scores.json").string(),
                               kFixtures + "/scanqa_apartment_predictions.json", kFixtures + "/scanqa_apartment.json"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("Top1 (EM)                   25.00"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("scoring: scanqa v1"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("METEOR (exact+stem)"), std::string::npos);
  const auto scores = read_json_file(temp / "scores.json");
  EXPECT_EQ(scores["benchmark"], "scanqa");
  EXPECT_EQ(scores["questions"], 4);
  EXPECT_EQ(scores["missing"], 1);
  EXPECT_EQ(scores["unmatched"], 1);
  EXPECT_EQ(scores["scoring"]["name"], "scanqa");
  EXPECT_EQ(scores["scores"]["Top1 (EM)"].get<double>(), 25.0);
  EXPECT_EQ(scores["scores"]["Top10 (EM)"].get<double>(), 50.0);
  EXPECT_EQ(scores["scores"]["EM-R"].get<double>(), 50.0);
  EXPECT_NEAR(scores["scores"]["Top1 (F-value)"].get<double>(), 45.0, 1e-9);
  EXPECT_NEAR(scores["scores"]["classes"]["Place"]["Top1 (F-value)"].get<double>(), 80.0, 1e-9);
  EXPECT_EQ(scores["scores"]["classes"]["Color"]["Top10 (EM)"].get<double>(), 100.0);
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
  EXPECT_EQ(scores["scoring"]["name"], "vsibench");  // the authors' rule unless told
  EXPECT_EQ(scores["scoring"]["version"], 1);
}

// lmms-eval samples files carry their questions: no gold file needed. The
// fixtures are sample lines as lmms-eval writes them, their metrics computed
// by the upstream process_results of each era (one "vsibench_score" before
// April 2026, one key per metric since). "5 chairs" for 5, "250" for 200,
// "b" for A: (1 + 0.6 + 0) / 3 either way.
TEST(GraftScore, LmmsEvalSamplesOfBothShapes) {
  for (const char* file : {"lmms_eval_samples_vsibench_score.jsonl", "lmms_eval_samples_vsibench.jsonl"}) {
    SCOPED_TRACE(file);
    const TempDir temp("graft-score");
    const CliResult run = graft_score({"--benchmark", "vsibench", "--output", (temp / "scores.json").string(),
                                       kFixtures + "/" + file});
    ASSERT_EQ(run.status, 0) << run.err;
    const auto scores = read_json_file(temp / "scores.json");
    EXPECT_EQ(scores["questions"], 3);
    EXPECT_EQ(scores["missing"], 0);
    EXPECT_NEAR(scores["results"]["vsibench"]["vsibench_overall"].get<double>(), 1.6 / 3, 1e-12);
    EXPECT_EQ(scores["results"]["vsibench"]["object_size_estimation_mra"].get<double>(), 0.6);
  }
}

// The rules part where the official code changed: "3cm" has no number under
// the authors' rule (its first word is no float) and is 3 under current
// lmms-eval; "There are three" likewise; "b" is B under both.
TEST(GraftScore, ScoringRuleChoosesTheNumberReading) {
  const TempDir temp("graft-score");
  std::ofstream(temp / "gold.jsonl")
      << R"({"scene_name": "s", "question_type": "object_counting", "question": "How many?", "ground_truth": "3"})" "\n"
      << R"({"scene_name": "s", "question_type": "object_abs_distance", "question": "How far?", "ground_truth": "3"})" "\n"
      << R"({"scene_name": "s", "question_type": "route_planning", "question": "Which?", "options": ["A. x", "B. y"], "ground_truth": "B"})" "\n";
  std::ofstream(temp / "pred.jsonl")
      << R"({"scene_name": "s", "question": "How many?", "prediction": "There are three"})" "\n"
      << R"({"scene_name": "s", "question": "How far?", "prediction": "3cm"})" "\n"
      << R"({"scene_name": "s", "question": "Which?", "options": ["A. x", "B. y"], "prediction": "b"})" "\n";
  std::map<std::string, json> by_rule;
  for (const char* rule : {"vsibench", "vsibench-lmms-current"}) {
    const CliResult run = graft_score({"--benchmark", "vsibench", "--scoring", rule, "--output",
                                       (temp / (std::string(rule) + ".json")).string(), (temp / "pred.jsonl").string(),
                                       (temp / "gold.jsonl").string()});
    ASSERT_EQ(run.status, 0) << run.err;
    by_rule[rule] = read_json_file(temp / (std::string(rule) + ".json"));
    EXPECT_EQ(by_rule[rule]["scoring"]["name"], rule);
  }
  const json& reference = by_rule["vsibench"]["results"]["vsibench"];
  const json& current = by_rule["vsibench-lmms-current"]["results"]["vsibench"];
  EXPECT_EQ(reference["object_counting_mra"].get<double>(), 0.0);
  EXPECT_EQ(reference["object_abs_distance_mra"].get<double>(), 0.0);
  EXPECT_EQ(current["object_counting_mra"].get<double>(), 1.0);
  EXPECT_EQ(current["object_abs_distance_mra"].get<double>(), 1.0);
  EXPECT_EQ(reference["route_planning_accuracy"].get<double>(), 1.0);
  EXPECT_EQ(current["route_planning_accuracy"].get<double>(), 1.0);
  EXPECT_EQ(graft_score({"--benchmark", "vsibench", "--scoring", "scanqa", (temp / "pred.jsonl").string(),
                         (temp / "gold.jsonl").string()})
                .status,
            2);
}

// lmms-eval's own file names and keys, and its samples read back by `graft
// score` to the same numbers.
TEST(GraftScore, WritesLmmsEvalFiles) {
  const TempDir temp("graft-score");
  const CliResult run = graft_score({"--benchmark", "vsibench", "--output-format", "lmms-eval", "--model", "org/graft-7b",
                                     "--output", (temp / "out").string(),
                                     kFixtures + "/vsibench_apartment_predictions.jsonl",
                                     kFixtures + "/vsibench_apartment.json"});
  ASSERT_EQ(run.status, 0) << run.err;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(temp / "out" / "org__graft-7b")) {
    files.push_back(entry.path());
  }
  ASSERT_EQ(files.size(), 2u);
  std::sort(files.begin(), files.end());
  const std::string results_name = files[0].filename().string(), samples_name = files[1].filename().string();
  EXPECT_TRUE(std::regex_match(results_name, std::regex(R"(\d{8}_\d{6}_results\.json)"))) << results_name;
  EXPECT_EQ(samples_name, results_name.substr(0, 15) + "_samples_vsibench.jsonl");

  const json results = read_json_file(files[0]);
  for (const char* key : {"results", "groups", "configs", "versions", "n-shot", "higher_is_better", "n-samples",
                          "config", "date"}) {
    EXPECT_TRUE(results.contains(key)) << key;
  }
  const json& task = results["results"]["vsibench"];
  EXPECT_EQ(task["alias"], "vsibench");
  EXPECT_EQ(task["vsibench_overall,none"].get<double>(), 0.533333);  // rounded as vsibench's aggregators do
  EXPECT_EQ(task["vsibench_overall_stderr,none"], "N/A");
  EXPECT_EQ(results["n-shot"]["vsibench"], 0);
  EXPECT_EQ(results["higher_is_better"]["vsibench"]["object_counting_mra"], true);
  EXPECT_EQ(results["configs"]["vsibench"]["metadata"]["graft_scoring"]["name"], "vsibench");

  std::ifstream samples(files[1]);
  std::string first;
  std::getline(samples, first);
  const json line = json::parse(first);
  for (const char* key : {"doc_id", "target", "filtered_resps", "doc_hash"}) EXPECT_TRUE(line.contains(key)) << key;
  const json& doc = line["vsibench_overall"];
  for (const char* key : {"id", "dataset", "scene_name", "question_type", "ground_truth", "prediction"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  const CliResult back = graft_score({"--benchmark", "vsibench", "--output", (temp / "back.json").string(),
                                      files[1].string()});
  ASSERT_EQ(back.status, 0) << back.err;
  EXPECT_NEAR(read_json_file(temp / "back.json")["results"]["vsibench"]["vsibench_overall"].get<double>(), 1.6 / 3,
              1e-12);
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
