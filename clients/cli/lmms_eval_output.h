// lmms-eval's own files for a VSI-Bench run, so its tooling reads GraFT's
// results as its own: <dir>/<model>/<date_id>_results.json with the keys its
// table printer and loaders dereference, and <date_id>_samples_vsibench.jsonl
// in its per-document schema (the processed document, prediction and score
// included, under each metric's key). docs/SCORING.md lists the keys.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metrics/scoring_rules.h"

namespace graft::cli {

struct LmmsEvalRun {
  std::string model;                   // the folder name, as lmms-eval sanitises it
  const metrics::ScoringRule* rule = nullptr;
  nlohmann::json config;               // lmms-eval's "config" (model, model_args, ...)
  // One per question, in order: the document (dataset, id, scene_name,
  // question_type, question, options, ground_truth), the prediction and its
  // score in [0, 1].
  struct Sample {
    nlohmann::ordered_json doc;
    std::string prediction;
    double score = 0;
  };
  std::vector<Sample> samples;
};

struct LmmsEvalFiles {
  std::filesystem::path results, samples;
};

// A question as VSI-Bench's dataset holds it (id, dataset, scene_name,
// question_type, question, options, ground_truth, in its column order).
nlohmann::ordered_json vsibench_document(long long id, const std::string& dataset, const std::string& scene_name,
                                         const std::string& question_type, const std::string& question,
                                         const std::vector<std::string>& options, const std::string& ground_truth);

// Writes both files under dir and returns their paths. The date id is
// lmms-eval's (UTC+8, %Y%m%d_%H%M%S).
LmmsEvalFiles write_lmms_eval(const std::filesystem::path& dir, const LmmsEvalRun& run);

// The date id lmms-eval names its files with, for a given Unix time.
std::string lmms_eval_date_id(long long unix_seconds);

}  // namespace graft::cli
