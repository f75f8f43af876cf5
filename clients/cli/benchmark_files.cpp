#include "benchmark_files.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cli_options.h"
#include "common/json_input.h"

namespace graft::cli {
namespace {

using json_input::InputError;
using json_input::Reader;
using nlohmann::json;

// Benchmark files are large but flat: ScanQA's val split is one array of 4,675
// records; a model's answer may be long.
json_input::Limits file_limits() {
  json_input::Limits limits;
  limits.max_depth = 16;
  limits.max_string_bytes = 1 << 20;
  limits.max_array_items = 10'000'000;
  limits.max_object_members = 1'000;
  return limits;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) usage_error("cannot open '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Each record with where it came from, for messages.
struct Located {
  json value;
  std::string where;  // "file" or "file:line"
};

// An lmms-eval sample line holds the document vsibench's process_results
// returned under its metric key: one key before April 2026, one per metric since.
const json* lmms_eval_document(const json& record) {
  if (!record.is_object() || !record.contains("doc_id")) return nullptr;
  for (const char* key : {"vsibench_score", "vsibench_overall"}) {
    const auto it = record.find(key);
    if (it != record.end() && it->is_object()) return &*it;
  }
  return nullptr;
}

std::vector<Located> located_records(const std::string& path) {
  const std::string content = read_file(path);
  std::vector<Located> out;
  const size_t first = content.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return out;
  // JSON lines start with an object and hold more than one line of them.
  bool lines = content[first] == '{';
  if (lines) {
    try {
      const json whole = json_input::parse(content, file_limits());
      if (!whole.contains("questions")) {
        const json* doc = lmms_eval_document(whole);
        return {{doc ? json(*doc) : whole, path}};
      }
      lines = false;
    } catch (const InputError&) {
    }
  }
  if (!lines) {
    json whole;
    try {
      whole = json_input::parse(content, file_limits());
    } catch (const InputError& e) {
      throw std::runtime_error(path + ": " + e.where() + ": " + e.problem());
    }
    const json& list = whole.is_object() && whole.contains("questions") ? whole["questions"] : whole;
    if (!list.is_array()) throw std::runtime_error(path + ": holds no list of records");
    for (const json& item : list) out.push_back({item, path});
    return out;
  }
  std::istringstream stream(content);
  std::string line;
  for (int n = 1; std::getline(stream, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(n);
    try {
      json record = json_input::parse(line, file_limits());
      if (const json* doc = lmms_eval_document(record)) record = json(*doc);
      out.push_back({std::move(record), where});
    } catch (const InputError& e) {
      throw std::runtime_error(where + ": " + e.where() + ": " + e.problem());
    }
  }
  return out;
}

// Reads each record with `read`, naming the record's place on a refusal.
template <typename T, typename F>
std::vector<T> read_each(const std::string& path, F read) {
  std::vector<T> out;
  const auto records = located_records(path);
  for (size_t i = 0; i < records.size(); ++i) {
    const std::string pointer = records[i].where == path ? "/" + std::to_string(i) : "";
    try {
      out.push_back(read(Reader(records[i].value, pointer)));
    } catch (const InputError& e) {
      throw std::runtime_error(records[i].where + ": " + e.where() + ": " + e.problem());
    }
  }
  return out;
}

// A ground truth or answer may be written as a number ("3" or 3).
std::string text_or_number(const Reader& r) {
  if (r.value().is_number()) return r.value().dump();
  return r.string();
}

std::string vsibench_key(const std::string& scene, const std::string& question, const std::vector<std::string>& options) {
  std::string key = scene + '\n' + question;
  for (const std::string& o : options) key += '\n' + o;
  return key;
}

std::vector<std::string> strings_or_empty(const Reader& r, std::string_view key) {
  std::vector<std::string> out;
  if (auto list = r.optional(key)) {
    for (const Reader& item : list->items()) out.push_back(item.string());
  }
  return out;
}

}  // namespace

std::vector<json> read_records(const std::string& path) {
  std::vector<json> out;
  for (auto& record : located_records(path)) out.push_back(std::move(record.value));
  return out;
}

std::string VsibenchQuestion::key() const { return vsibench_key(scene_name, question, options); }

std::vector<VsibenchQuestion> read_vsibench(const std::string& path) {
  return read_each<VsibenchQuestion>(path, [](const Reader& r) {
    r.expect_object();
    VsibenchQuestion q;
    q.scene_name = r.field("scene_name").nonempty_string();
    q.question_type = r.field("question_type").nonempty_string();
    q.question = r.field("question").nonempty_string();
    q.ground_truth = text_or_number(r.field("ground_truth"));
    q.options = strings_or_empty(r, "options");
    if (auto dataset = r.optional("dataset")) q.dataset = dataset->string();
    if (auto id = r.optional("id")) q.id = id->integer(0);
    return q;
  });
}

std::vector<ScanqaQuestion> read_scanqa(const std::string& path) {
  return read_each<ScanqaQuestion>(path, [](const Reader& r) {
    r.expect_object();
    ScanqaQuestion q;
    q.question_id = r.field("question_id").nonempty_string();
    q.scene_id = r.field("scene_id").nonempty_string();
    q.question = r.field("question").nonempty_string();
    q.answers = strings_or_empty(r, "answers");
    if (auto ids = r.optional("object_ids")) {
      for (const Reader& id : ids->items()) q.object_ids.push_back(id.integer(0));
    }
    q.object_names = strings_or_empty(r, "object_names");
    return q;
  });
}

std::map<std::string, std::vector<std::string>> read_predictions(const std::string& path,
                                                                 const std::string& benchmark) {
  std::map<std::string, std::vector<std::string>> out;
  using Row = std::pair<std::string, std::vector<std::string>>;
  const auto rows = read_each<Row>(path, [&](const Reader& r) {
    r.expect_object();
    std::vector<std::string> answers;
    if (r.optional("answer_top10")) {
      answers = strings_or_empty(r, "answer_top10");
    } else if (auto prediction = r.optional("prediction")) {
      answers = {text_or_number(*prediction)};
    } else {
      answers = {text_or_number(r.field("answer"))};
    }
    if (benchmark == "scanqa") return Row(r.field("question_id").nonempty_string(), answers);
    return Row(vsibench_key(r.field("scene_name").nonempty_string(), r.field("question").string(),
                            strings_or_empty(r, "options")),
               answers);
  });
  for (const auto& [key, answers] : rows) out[key] = answers;
  return out;
}

bool is_lmms_eval_samples(const std::string& path) {
  const std::string content = read_file(path);
  const std::string first = content.substr(0, content.find('\n'));
  try {
    return lmms_eval_document(json_input::parse(first, file_limits())) != nullptr;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace graft::cli
