// Orchestration (paper Figure 1, right): a question is parsed, routed to ONE
// module (symbolic tools, BEV, egocentric frames), that module's evidence is
// gathered, and a backbone answers from it. The "rules" backbone answers
// deterministically wherever the evidence determines the answer and otherwise
// says needs_model; an MLLM backbone (any implementation of Backbone) reads
// the evidence as text and images.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bev/bev.h"
#include "common/json_input.h"
#include "ego/ego.h"
#include "query/query.h"
#include "scene/scene.h"

namespace graft::answer {

// ------------------------------------------------------------ backbone --

// A protocol-neutral chat turn: the model client (OpenAI-compatible, libcurl)
// implements Backbone outside core, so core stays free of HTTP.
struct ModelImage {
  std::string bytes;  // the encoded image file
  std::string mime;   // image/png | image/jpeg | image/webp
};

struct ModelToolCall {
  std::string id;
  std::string name;
  nlohmann::json arguments = nlohmann::json::object();
};

struct ModelMessage {
  std::string role;  // system | user | assistant | tool
  std::string text;
  std::vector<ModelImage> images;            // user turns only
  std::vector<ModelToolCall> tool_calls;     // assistant turns that called tools
  std::string tool_call_id;                  // tool turns
};

struct ModelRequest {
  std::vector<ModelMessage> messages;
  nlohmann::json tools;  // null, or OpenAI function definitions offered to the model
  std::string request_id;  // AnswerRequest::request_id, for the model server's log
};

struct ModelReply {
  std::string text;
  std::vector<ModelToolCall> tool_calls;
  std::string model;
  nlohmann::json usage = nlohmann::json::object();
  std::string raw;
  double latency_ms = 0;
};

class Backbone {
 public:
  // A place among the model's calls, held for the whole of one answer.
  class Admission {
   public:
    virtual ~Admission() = default;
  };

  virtual ~Backbone() = default;
  // Taken before an answer's evidence is gathered, so an answer the model
  // cannot take now is refused before any rendering. Null where the backbone
  // limits nothing. Throws graft::Error (RateLimited 429, UpstreamTimeout 504).
  virtual std::unique_ptr<Admission> admit() const { return nullptr; }
  // Throws graft::Error (Upstream 502, UpstreamTimeout 504, ...) on failure.
  virtual ModelReply complete(const ModelRequest& request) const = 0;
  virtual std::string name() const = 0;  // the model name, for the response
};

// ------------------------------------------------------------- request --

enum class Module { Tools, Bev, Ego, SerializedGraph, Video };
const char* module_name(Module module);

// The server config's "answer" section, read and checked here (as
// ego::Params is): the frame budgets a request gets and may ask for.
struct Budgets {
  int max_k = 32;        // the largest k a request may ask for, in [1, 1000]
  int video_frames = 8;  // frames the "video" baseline sends when a request names no k, in [1, max_k]
  // Frame scores (frames x targets) one request may cost, for the ranking
  // routes and the ego evidence alike (ego::rank_frames), in [1000, 1e12].
  std::size_t max_frame_scores = 2000000;
  // Every key required, no others; a wrong type or range throws
  // json_input::InputError with its pointer.
  static Budgets from_json(const json_input::Reader& section);
  nlohmann::json to_json() const;
};

struct Settings {
  ego::Params ego;     // Table A1 defaults; a request's k overrides ego.k
  bev::Settings bev;   // the canvas of BEV calls
  Budgets budgets;
  int max_images = 8;  // images sent to the model in one request
};

struct AnswerRequest {
  std::string question;
  std::vector<std::string> options;
  std::string backbone = "rules";  // rules | mllm
  std::string routing = "rules";   // rules | model
  std::string method = "graft";    // graft | serialized_graph | video | tools | bev | ego
  std::optional<int> k;            // egocentric frame budget
  bool include_evidence = true;
  // The caller's request id (HTTP X-Request-Id), sent with every model call.
  std::string request_id;
};

struct Timings {
  double parse_ms = 0, evidence_ms = 0, model_ms = 0, total_ms = 0;
};

struct AnswerResult {
  nlohmann::json answer;    // option letter, number, or null when needs_model
  std::string answer_text;  // the option text, the number with its unit, or the model's reply
  std::string family;
  std::string module;
  std::string backbone;
  bool needs_model = false;
  std::string needs_model_reason;  // when needs_model: the role and the cause
  nlohmann::json evidence = nlohmann::json::object();
  nlohmann::json model;     // null, or {name, raw_reply, usage, routing_call?}
  Timings timings;

  nlohmann::json to_json(bool include_evidence) const;
};

// Loads the scene's frame images (paths relative to scene.base_dir()); a missing
// image is skipped, never served from outside the scene folder.
using ImageReader = std::function<std::optional<ModelImage>(const scene::Scene&, const scene::Frame&)>;
ImageReader file_image_reader();

class Orchestrator {
 public:
  // `model` may be null: then backbone "mllm" and routing "model" are 400s.
  Orchestrator(Settings settings, std::shared_ptr<const Backbone> model,
               ImageReader images = file_image_reader());

  // Bad request fields -> InvalidRequest naming the field; unparseable
  // question -> Unprocessable; model failures propagate (502/504).
  AnswerResult answer(const scene::Scene& scene, const AnswerRequest& request) const;

  // The module and tool definitions offered to the model for routing "model".
  nlohmann::json routing_tools() const;

 private:
  Settings settings_;
  std::shared_ptr<const Backbone> model_;
  ImageReader images_;
};

// ------------------------------------------------------ reply reading --

// The option letter a reply chooses. `options` are the question's options,
// either "A. left" style or bare texts (lettered A, B, ... in order).
// Understands "B", "b.", "(B)", "Answer: B", "**B**", "B. left" and the
// option text itself; nullopt when the reply names no single option.
std::optional<std::string> normalize_choice(const std::string& reply,
                                            const std::vector<std::string>& options);

// The number a reply states: the first one after an "answer" marker, else
// the first in the text. Units are not converted ("350 cm" is 350); thousands
// separators and the words zero..twenty are understood.
std::optional<double> normalize_number(const std::string& reply);

// The module the rules router picks for a family (paper: tools for metric
// tasks, BEV for direction and routes, ego for appearance and attributes).
Module route_family(query::Family family);

}  // namespace graft::answer
