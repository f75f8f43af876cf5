// The scores of the upstream scorers themselves, run on a designed table of
// answers (tests/metrics/golden/*.json, with the repository, commit and
// functions each came from): every rule must reproduce them exactly.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/error.h"
#include "metrics/metrics.h"
#include "metrics/scanqa_metrics.h"
#include "metrics/scoring_rules.h"
#include "wire/wire.h"

namespace graft::metrics {
namespace {

using nlohmann::json;

json golden(const std::string& name) {
  std::ifstream in(std::string(GRAFT_GOLDEN_DIR) + "/" + name);
  EXPECT_TRUE(in.good()) << name;
  return json::parse(in);
}

TEST(VsibenchGolden, EveryAnswerScoresAsTheReferenceScoresIt) {
  const json doc = golden("vsibench.json");
  int compared = 0, refused = 0;
  for (const char* name : {"vsibench", "vsibench-lmms-current"}) {
    const ScoringRule& rule = scoring_rule(name, "vsibench");
    for (const json& row : doc["rows"]) {
      if (row.contains("gap")) continue;
      const std::string type = row["question_type"], prediction = row["prediction"], truth = row["ground_truth"];
      const json& expected = row[name];
      SCOPED_TRACE(std::string(name) + ": " + type + " '" + prediction + "' vs '" + truth + "'");
      if (expected.is_string()) {  // the reference raises: refused here
        EXPECT_THROW(score_answer(type, prediction, truth, rule.vsibench), Error);
        ++refused;
        continue;
      }
      EXPECT_EQ(score_answer(type, prediction, truth, rule.vsibench), expected.get<double>());
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(refused, 0);
}

TEST(VsibenchGolden, MraOnTheHundredthGridWithoutSlack) {
  const json doc = golden("vsibench.json");
  int pairs = 0;
  for (const json& line : doc["mra_grid"]) {
    const std::string text = line;
    const std::string target = text.substr(0, text.find(' '));
    const std::string digits = text.substr(text.find(' ') + 1);
    ASSERT_EQ(digits.size(), 201u);
    for (int p = 0; p <= 200; ++p) {
      char prediction[16];
      std::snprintf(prediction, sizeof prediction, "%.2f", p / 100.0);
      const double expected = digits[p] == 'X' ? 1.0 : (digits[p] - '0') / 10.0;
      ASSERT_EQ(mean_relative_accuracy(*python_float(prediction), *python_float(target)), expected)
          << prediction << " vs " << target;
      ++pairs;
    }
  }
  EXPECT_EQ(pairs, 100 * 201);
}

// Aggregates in the reference's order and floating point: the reference's
// percent dict for `vsibench`, current lmms-eval's 6-digit values for the other.
TEST(VsibenchGolden, AggregatesMatchToTheLastBit) {
  const json doc = golden("vsibench.json");
  for (const char* name : {"vsibench", "vsibench-lmms-current"}) {
    SCOPED_TRACE(name);
    const ScoringRule& rule = scoring_rule(name, "vsibench");
    Scoreboard board;
    for (const json& row : doc["rows"]) {
      if (row.contains("gap") || row[name].is_string()) continue;
      board.add_answer(row["question_type"], row["prediction"], row["ground_truth"], rule.vsibench);
    }
    const json& expected = doc["aggregate"][name];
    const json metrics = wire::lmms_eval_metrics(board, 1);
    if (rule.vsibench == VsibenchRule::Reference) {
      EXPECT_EQ(*board.overall(), expected["overall"].get<double>());
      for (const TaskScore& t : board.tasks()) {
        // The reference's own key names: MRA for numeric tasks, accuracy for choices.
        const bool numeric = t.task != "object_rel_direction" && question_type(t.task).kind == AnswerKind::Numeric;
        const std::string key = t.task + (numeric ? "_MRA:.5:.95:.05" : "_accuracy");
        EXPECT_EQ(t.score, expected[key].get<double>()) << key;
      }
    } else {
      EXPECT_EQ(lmms_eval_rounded(*board.overall_fraction()), expected["overall"].get<double>());
      for (const auto& [key, value] : metrics.items()) {
        if (key == "vsibench_overall") continue;
        EXPECT_EQ(lmms_eval_rounded(value.get<double>()), expected[key].get<double>()) << key;
      }
    }
  }
}

TEST(ScanqaGolden, ExactMatchAndFValueAsScorePyComputesThem) {
  const json doc = golden("scanqa.json");
  std::vector<ScanqaItem> items;
  int compared = 0;
  for (const json& row : doc["rows"]) {
    const std::vector<std::string> answers = row["answers"], top10 = row["answer_top10"];
    SCOPED_TRACE(row["question_id"].get<std::string>() + ": '" + top10.front() + "'");
    EXPECT_EQ(scanqa_question_class(row["question"].get<std::string>()), row["class"]);
    if (row.contains("error")) {  // score.py divides by zero on an empty answer; 0 here
      EXPECT_EQ(scanqa_f_value(top10.front(), answers), 0.0);
      continue;
    }
    items.push_back({row["question_id"], row["question"], answers, top10});
    const ScanqaReport one = score_scanqa({items.back()});
    EXPECT_EQ(one.all.top1_em, row["Top1 (EM)"].get<double>());
    EXPECT_EQ(one.all.top10_em, row["Top10 (EM)"].get<double>());
    if (row.value("lemma_sensitive", false)) continue;
    EXPECT_EQ(one.all.f_value, row["Top1 (F-value)"].get<double>());
    ++compared;
  }
  EXPECT_GT(compared, 25);
  const ScanqaReport all = score_scanqa(items);
  const json& total = doc["total_over_scoreable_rows"];
  EXPECT_EQ(all.all.top1_em, total["Top1 (EM)"].get<double>());
  EXPECT_EQ(all.all.top10_em, total["Top10 (EM)"].get<double>());
}

}  // namespace
}  // namespace graft::metrics
