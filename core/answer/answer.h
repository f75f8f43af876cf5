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
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "bev/bev.h"
#include "ego/ego.h"
#include "query/query.h"
#include "scene/scene.h"
#include "tools/tools.h"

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
  // The model's JSON arguments, serialized: opaque to the core, which echoes
  // them in the trace and has the edge read them once (ModelFormats::read_call).
  std::string arguments = "{}";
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
  // Empty, or the OpenAI function definitions offered to the model
  // (serialized JSON, passed through to the model server as they are).
  std::string tools;
  std::string request_id;  // AnswerRequest::request_id, for the model server's log
};

// What the model server reports it spent; absent counts were not reported.
struct ModelUsage {
  std::optional<long> prompt_tokens, completion_tokens;
  std::optional<int> attempts;  // requests the model client made for this reply
};

struct ModelReply {
  std::string text;
  std::vector<ModelToolCall> tool_calls;
  std::string model;
  ModelUsage usage;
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

// ---------------------------------------------------------- module calls --

// One call into one module: the rules router builds it from the parsed
// question; a model's function call is read into it once, at the edge
// (ModelFormats::read_call). The tool calls are tools::CountCall ... RoomCall.
struct RelativeDirectionCall {  // bev_relative_direction
  bev::RelativeDirectionRequest request;
};
struct RouteCall {  // bev_route
  bev::RouteRequest request;
};
struct EgoFramesCall {  // ego_frames
  std::vector<std::string> classes, object_ids;
  ego::Params params;  // the settings' with the call's k
};
struct AppearanceOrderCall {  // appearance_order
  std::vector<std::string> classes;
  ego::Params params;
};
// The baselines' inputs: the scene itself, and k evenly spaced frames.
struct SerializedGraphCall {};
struct VideoCall {
  int k = 0;
};
using ModuleCall = std::variant<tools::CountCall, tools::SizeCall, tools::DistanceCall, tools::ProximityCall,
                                tools::RoomCall, RelativeDirectionCall, RouteCall, EgoFramesCall,
                                AppearanceOrderCall, SerializedGraphCall, VideoCall>;
// The function name a model calls it by: a tool name, bev_relative_direction,
// bev_route, ego_frames, appearance_order; serialized_graph, video.
const char* call_name(const ModuleCall& call);

// ------------------------------------------------------------- evidence --

// A call the module refused for a role the question leaves undetermined
// (why a model is needed, not a fault of the request): the module's message.
struct Refusal {
  std::string error;
};
// The serialized-graph baseline's input: the scene itself.
struct SerializedGraph {
  size_t objects = 0;
};
// Frames sent as images: the video baseline's even samples (frame indices),
// or the ego ranking with the positions of the frames whose image was read.
struct VideoFrames {
  std::vector<int> frames;
};
struct EgoFrames {
  ego::Ranking ranking;
  std::vector<size_t> shown;  // positions in scene.frames(), in image order
};

// What the module returned, as it returned it.
using Result = std::variant<Refusal, tools::ToolResult, bev::RelativeDirectionResult, bev::RouteResult, EgoFrames,
                            ego::AppearanceOrder, SerializedGraph, VideoFrames>;

struct Evidence {
  Module module = Module::Tools;
  ModuleCall call;
  // The call as a model made it, when it chose the module: the reply echoes
  // the arguments it sent, not their reading.
  std::optional<ModelToolCall> model_call;
  Result result;
  std::vector<ModelImage> images;  // BEV render or frames, in order

  // The result when it is a T, else null; tool<T> for one tool's result.
  template <typename T>
  const T* as() const {
    return std::get_if<T>(&result);
  }
  template <typename T>
  const T* tool() const {
    const auto* tool_result = as<tools::ToolResult>();
    return tool_result ? std::get_if<T>(tool_result) : nullptr;
  }
};

// The server config's "answer" section, read and checked here (as
// ego::Params is): the frame budgets a request gets and may ask for.
struct Budgets {
  int max_k = 32;        // the largest k a request may ask for, in [1, 1000]
  int video_frames = 8;  // frames the "video" baseline sends when a request names no k, in [1, max_k]
  // Frame scores (frames x targets) one request may cost, for the ranking
  // routes and the ego evidence alike (ego::rank_frames), in [1000, 1e12].
  std::size_t max_frame_scores = 2000000;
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

// The benchmark's answer: none (needs_model, or a reply that names nothing),
// an option letter, a count, a number (metres, centimetres, square metres as
// the family asks), or a model's free text where the family has no format.
struct OptionLetter {
  std::string letter;
};
using Answer = std::variant<std::monostate, OptionLetter, int, double, std::string>;

// Which model took part, and how.
struct ModelTrace {
  std::string name;
  // When the model answered: its reply as sent, and what it cost.
  std::optional<std::string> raw_reply;
  std::optional<ModelUsage> usage;
  std::optional<ModelToolCall> routing_call;  // when the model chose the module
};

struct AnswerResult {
  Answer answer;
  std::string answer_text;  // the option text, the number with its unit, or the model's reply
  query::Family family = query::Family::ObjectCounting;
  std::string backbone;     // as the request named it
  bool needs_model = false;
  std::string needs_model_reason;  // when needs_model: the role and the cause
  Evidence evidence;               // evidence.module is the module that answered
  query::ParsedQuestion question;  // as the evidence shows it
  bool unparsed_reply = false;     // a model replied, and the reply named no answer
  std::optional<ModelTrace> model;
  Timings timings;
};

// The JSON a model reads and writes, which the core never writes or reads
// itself: the edge supplies it (the server, the wire layer's).
class ModelFormats {
 public:
  virtual ~ModelFormats() = default;
  // The module calls offered to a routing model (serialized OpenAI function
  // definitions).
  virtual std::string definitions() const = 0;
  // A model's function call as the typed call it names. Unknown name ->
  // NotFound; bad arguments -> json_input::InputError or BadArgument.
  virtual ModuleCall read_call(const ModelToolCall& call, const Settings& settings) const = 0;
  // A result as the reply's evidence shows it (serialized JSON): what a model
  // reads of a tool's result, and of the call it routed to.
  virtual std::string result_text(const scene::Scene& scene, const Evidence& evidence) const = 0;
};

// Loads the scene's frame images (paths relative to scene.base_dir()); a missing
// image is skipped, never served from outside the scene folder.
using ImageReader = std::function<std::optional<ModelImage>(const scene::Scene&, const scene::Frame&)>;
ImageReader file_image_reader();

class Orchestrator {
 public:
  // `model` may be null: then backbone "mllm" and routing "model" are 400s,
  // and `formats` may be null too (it is needed only to talk to a model).
  Orchestrator(Settings settings, std::shared_ptr<const Backbone> model,
               std::shared_ptr<const ModelFormats> formats, ImageReader images = file_image_reader());

  // Bad request fields -> BadArgument naming the field; unparseable
  // question -> Unparseable; model failures propagate (502/504).
  AnswerResult answer(const scene::Scene& scene, const AnswerRequest& request) const;

 private:
  Settings settings_;
  std::shared_ptr<const Backbone> model_;
  std::shared_ptr<const ModelFormats> formats_;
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
