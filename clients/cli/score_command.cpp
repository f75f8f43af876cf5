#include "score_command.h"

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "benchmark_files.h"
#include "metrics/metrics.h"
#include "metrics/scanqa_metrics.h"

namespace graft::cli {
namespace {

using nlohmann::json;

const char* kMeteorNote =
    "METEOR here aligns exact words and Porter stems only; METEOR 1.5 adds WordNet synonyms and a "
    "paraphrase table, weighs function words apart, stems with Snowball and searches for the alignment "
    "with the fewest chunks, so its scores are higher where answers use synonyms or paraphrases";
const char* kFValueNote = "the F-value compares words as written; ScanQA's scorer lemmatises them with WordNet first";

// Counts the predictions no gold question asked for.
template <typename Keys>
int unmatched(const std::map<std::string, std::string>& predictions, const Keys& gold_keys) {
  int n = 0;
  for (const auto& entry : predictions) n += gold_keys.count(entry.first) ? 0 : 1;
  return n;
}

json score_scanqa_files(const Options& o, const std::map<std::string, std::string>& predictions) {
  std::vector<metrics::ScanqaItem> items;
  std::map<std::string, bool> asked;
  int missing = 0;
  for (size_t g = 1; g < o.positional.size(); ++g) {
    for (const ScanqaQuestion& q : read_scanqa(o.positional[g])) {
      if (q.answers.empty()) {
        throw std::runtime_error(o.positional[g] + ": question " + q.question_id +
                                 " has no answers (ScanQA's test splits cannot be scored)");
      }
      const auto it = predictions.find(q.question_id);
      if (it == predictions.end()) ++missing;
      const std::string prediction = it == predictions.end() ? "" : metrics::normalize_scanqa_answer(it->second);
      items.push_back({q.question_id, q.question, q.answers, prediction});
      asked[q.question_id] = true;
    }
  }
  const metrics::ScanqaReport report = metrics::score_scanqa(items);
  std::cout << report.table();
  json out = {{"scores", report.to_json()},
              {"notes", {{"METEOR", kMeteorNote}, {"F-value", kFValueNote}}},
              {"questions", report.questions},
              {"missing", missing},
              {"unmatched", unmatched(predictions, asked)}};
  return out;
}

json score_vsibench_files(const Options& o, const std::map<std::string, std::string>& predictions) {
  metrics::Scoreboard board;
  std::map<std::string, bool> asked;
  int missing = 0;
  for (size_t g = 1; g < o.positional.size(); ++g) {
    for (const VsibenchQuestion& q : read_vsibench(o.positional[g])) {
      const auto it = predictions.find(q.key());
      if (it == predictions.end()) ++missing;
      board.add_answer(q.question_type, it == predictions.end() ? "" : it->second, q.ground_truth);
      asked[q.key()] = true;
    }
  }
  std::cout << board.table();
  return {{"scores", board.to_json()},
          {"results", {{"vsibench", board.lmms_eval_metrics(1)}}},
          {"results_percent", {{"vsibench", board.lmms_eval_metrics(100)}}},
          {"questions", board.questions()},
          {"missing", missing},
          {"unmatched", unmatched(predictions, asked)}};
}

}  // namespace

int run_score(const Options& o) {
  if (o.benchmark.empty()) usage_error("score needs --benchmark vsibench|scanqa");
  if (o.positional.size() < 2) usage_error("score needs PREDICTIONS and at least one GOLD file");
  const auto predictions = read_predictions(o.positional[0], o.benchmark);
  json out = o.benchmark == "scanqa" ? score_scanqa_files(o, predictions) : score_vsibench_files(o, predictions);
  out["benchmark"] = o.benchmark;
  out["predictions"] = o.positional[0];
  out["gold"] = std::vector<std::string>(o.positional.begin() + 1, o.positional.end());
  if (out["missing"].get<int>() > 0) {
    std::cout << out["missing"].get<int>() << " questions had no prediction (scored as empty answers)\n";
  }
  if (out["unmatched"].get<int>() > 0) {
    std::cout << out["unmatched"].get<int>() << " predictions matched no question (ignored)\n";
  }
  const std::string path = o.output.empty() ? o.positional[0] + ".scores.json" : o.output;
  std::ofstream file(path);
  file << out.dump(2) << "\n";
  if (!file) throw std::runtime_error("cannot write '" + path + "'");
  std::cerr << "scores written to " << path << "\n";
  return 0;
}

}  // namespace graft::cli
