// The benchmark files `graft eval` and `graft score` read: VSI-Bench question
// files, ScanQA's JSON (question_id, scene_id, question, answers, object_ids,
// object_names), and prediction files, each a JSON array, an object with a
// "questions" array, or JSON lines. All through json_input; a refusal is a
// std::runtime_error naming the file, the line for JSON lines, and the pointer.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace graft::cli {

// A file that cannot be opened is a usage error (exit code 2).
std::vector<nlohmann::json> read_records(const std::string& path);

struct VsibenchQuestion {
  std::string scene_name, question_type, question, ground_truth;
  std::vector<std::string> options;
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

// Predictions by key: for ScanQA the question_id, with the answer from
// "answer_top10"[0] (ScanQA's own prediction files), "prediction" or "answer";
// for VSI-Bench VsibenchQuestion::key() of the record's scene_name, question
// and options, with the answer from "prediction" or "answer".
std::map<std::string, std::string> read_predictions(const std::string& path, const std::string& benchmark);

}  // namespace graft::cli
