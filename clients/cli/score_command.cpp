#include "score_command.h"

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "benchmark_files.h"
#include "lmms_eval_output.h"
#include "metrics/metrics.h"
#include "metrics/scanqa_metrics.h"
#include "wire/wire.h"

namespace graft::cli {
namespace {

using nlohmann::json;

const char* kMeteorNote =
    "METEOR here aligns exact words and Porter stems only; METEOR 1.5 adds WordNet synonyms and a "
    "paraphrase table, weighs function words apart, stems with Snowball and searches for the alignment "
    "with the fewest chunks, so its scores are higher where answers use synonyms or paraphrases";
const char* kFValueNote = "the F-value compares words as written; ScanQA's scorer lemmatises them with WordNet first";
const char* kEmRNote =
    "EM-R is the refined exact match of later generative-model papers: both sides lower-cased, first line only, "
    "punctuation dropped; Top1 (EM) and Top10 (EM) compare the answers as given, as ScanQA's scorer does";

using Predictions = std::map<std::string, std::vector<std::string>>;

// Counts the predictions no gold question asked for.
template <typename Keys>
int unmatched(const Predictions& predictions, const Keys& gold_keys) {
  int n = 0;
  for (const auto& entry : predictions) n += gold_keys.count(entry.first) ? 0 : 1;
  return n;
}

// The gold files: those given, or the predictions file itself when it is an
// lmms-eval samples file (each line carries its question).
std::vector<std::string> gold_files(const Options& o) {
  if (o.positional.size() > 1) return {o.positional.begin() + 1, o.positional.end()};
  if (o.benchmark == "vsibench" && is_lmms_eval_samples(o.positional[0])) return {o.positional[0]};
  usage_error("score needs PREDICTIONS and at least one GOLD file (an lmms-eval samples file is its own)");
}

json score_scanqa_files(const std::vector<std::string>& gold, const Predictions& predictions) {
  std::vector<metrics::ScanqaItem> items;
  std::map<std::string, bool> asked;
  int missing = 0;
  for (const std::string& path : gold) {
    for (const ScanqaQuestion& q : read_scanqa(path)) {
      if (q.answers.empty()) {
        throw std::runtime_error(path + ": question " + q.question_id +
                                 " has no answers (ScanQA's test splits cannot be scored)");
      }
      const auto it = predictions.find(q.question_id);
      if (it == predictions.end()) ++missing;
      items.push_back({q.question_id, q.question, q.answers,
                       it == predictions.end() ? std::vector<std::string>{} : it->second});
      asked[q.question_id] = true;
    }
  }
  const metrics::ScanqaReport report = metrics::score_scanqa(items);
  std::cout << report.table();
  return {{"scores", wire::to_json(report)},
          {"notes", {{"METEOR", kMeteorNote}, {"F-value", kFValueNote}, {"EM-R", kEmRNote}}},
          {"questions", report.all.questions},
          {"missing", missing},
          {"unmatched", unmatched(predictions, asked)}};
}

json score_vsibench_files(const std::vector<std::string>& gold, const Predictions& predictions,
                          const metrics::ScoringRule& rule, LmmsEvalRun& run) {
  metrics::Scoreboard board;
  std::map<std::string, bool> asked;
  int missing = 0;
  for (const std::string& path : gold) {
    for (const VsibenchQuestion& q : read_vsibench(path)) {
      const auto it = predictions.find(q.key());
      if (it == predictions.end()) ++missing;
      const std::string answer = it == predictions.end() || it->second.empty() ? "" : it->second.front();
      const double score = board.add_answer(q.question_type, answer, q.ground_truth, rule.vsibench);
      asked[q.key()] = true;
      const long long id = q.id ? *q.id : static_cast<long long>(run.samples.size());
      run.samples.push_back({vsibench_document(id, q.dataset, q.scene_name, q.question_type, q.question, q.options,
                                               q.ground_truth),
                             answer, score});
    }
  }
  std::cout << board.table();
  return {{"scores", wire::to_json(board)},
          {"results", {{"vsibench", wire::lmms_eval_metrics(board, 1)}}},
          {"results_percent", {{"vsibench", wire::lmms_eval_metrics(board, 100)}}},
          {"questions", board.questions()},
          {"missing", missing},
          {"unmatched", unmatched(predictions, asked)}};
}

}  // namespace

int run_score(const Options& o) {
  if (o.benchmark.empty()) usage_error("score needs --benchmark vsibench|scanqa");
  if (o.positional.empty()) usage_error("score needs PREDICTIONS and at least one GOLD file");
  const metrics::ScoringRule& rule = scoring_rule_of(o);
  const bool lmms_eval = o.output_format == "lmms-eval";
  if (lmms_eval && (o.benchmark != "vsibench" || o.output.empty())) {
    usage_error("--output-format lmms-eval writes VSI-Bench scores into --output DIR");
  }
  const std::vector<std::string> gold = gold_files(o);
  const auto predictions = read_predictions(o.positional[0], o.benchmark);
  std::cout << "scoring: " << rule.label() << " (" << rule.reference << ")\n";
  LmmsEvalRun run;
  run.model = o.model.empty() ? "graft_score" : o.model;
  run.rule = &rule;
  run.config = {{"model", run.model}, {"model_args", "predictions=" + o.positional[0]}, {"bootstrap_iters", 0}};
  json out = o.benchmark == "scanqa" ? score_scanqa_files(gold, predictions)
                                     : score_vsibench_files(gold, predictions, rule, run);
  out["benchmark"] = o.benchmark;
  out["scoring"] = wire::to_json(rule);
  out["predictions"] = o.positional[0];
  out["gold"] = gold;
  if (out["missing"].get<int>() > 0) {
    std::cout << out["missing"].get<int>() << " questions had no prediction (scored as empty answers)\n";
  }
  if (out["unmatched"].get<int>() > 0) {
    std::cout << out["unmatched"].get<int>() << " predictions matched no question (ignored)\n";
  }
  if (lmms_eval) {
    const LmmsEvalFiles files = write_lmms_eval(o.output, run);
    std::cerr << "lmms-eval files: " << files.results.string() << " and " << files.samples.string() << "\n";
    return 0;
  }
  const std::string path = o.output.empty() ? o.positional[0] + ".scores.json" : o.output;
  std::ofstream file(path);
  file << out.dump(2) << "\n";
  if (!file) throw std::runtime_error("cannot write '" + path + "'");
  std::cerr << "scores written to " << path << "\n";
  return 0;
}

}  // namespace graft::cli
