// The benchmark files `graft eval` and `graft score` read: VSI-Bench question
// files, ScanQA's JSON (question_id, scene_id, question, answers, object_ids,
// object_names), and prediction files, each a JSON array, an object with a
// "questions" array, or JSON lines. All through json_input; a refusal is a
// std::runtime_error naming the file, the line for JSON lines, and the pointer.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace graft::cli {

// A file that cannot be opened is a usage error (exit code 2).
std::vector<nlohmann::json> read_records(const std::string& path);

struct VsibenchQuestion {
  std::string scene_name, question_type, question, ground_truth;
  std::vector<std::string> options;
  std::string dataset;          // "scannet", "arkitscenes", ...; empty when the file has none
  std::optional<long long> id;  // VSI-Bench's question id, when the file has it
  // Matches a prediction to its question: scene, question text and options
  // (VSI-Bench's files carry no question id).
  std::string key() const;
};
std::vector<VsibenchQuestion> read_vsibench(const std::string& path);

struct ScanqaQuestion {
  std::string question_id, scene_id, question;
  std::vector<std::string> answers;  // empty in ScanQA's test splits
  std::vector<long long> object_ids;
  std::vector<std::string> object_names;
};
std::vector<ScanqaQuestion> read_scanqa(const std::string& path);

// Predictions by key, each the ranked answers (one unless ScanQA's
// "answer_top10" gives more): for ScanQA the question_id, the answers from
// "answer_top10" (ScanQA's pred.json), "prediction" or "answer"; for VSI-Bench
// VsibenchQuestion::key() of the record's scene_name, question and options,
// the answer from "prediction" or "answer". A line of an lmms-eval samples
// file is read as the processed document it holds under "vsibench_score"
// (lmms-eval before April 2026) or "vsibench_overall" (since).
std::map<std::string, std::vector<std::string>> read_predictions(const std::string& path,
                                                                 const std::string& benchmark);
// The file is an lmms-eval samples file (its questions and answers are in it).
bool is_lmms_eval_samples(const std::string& path);

}  // namespace graft::cli
