// Private to the answer module: one call into one module, and the evidence it
// returns. The rules router builds the call from the parsed question; the
// model router receives it as a function call. Either way it runs here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "answer/answer.h"
#include "bev/bev.h"
#include "ego/ego.h"
#include "tools/tools.h"

namespace graft::answer::detail {

struct ModuleCall {
  std::string name;  // a tool name, or bev_relative_direction, bev_route, ego_frames, appearance_order
  nlohmann::json arguments = nlohmann::json::object();
};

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

// What the module returned, as it returned it; JSON is made only for the
// reply (result_json) and the model's text (model_instruction).
using Result = std::variant<Refusal, tools::ToolResult, bev::RelativeDirectionResult, bev::RouteResult, EgoFrames,
                            ego::AppearanceOrder, SerializedGraph, VideoFrames>;

struct Evidence {
  Module module = Module::Tools;
  ModuleCall call;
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

// The result's JSON view, as the reply's evidence.result carries it.
nlohmann::json result_json(const scene::Scene& scene, const Evidence& evidence);
// What a model reads besides the images (model_instruction puts it first).
std::string evidence_text(const scene::Scene& scene, const Evidence& evidence);

// The definitions of every module call, in the OpenAI function-calling format.
nlohmann::json module_call_definitions();

// The call the rules router makes for a parsed question under a module.
// Throws Unprocessable when the question lacks what the module needs.
ModuleCall call_for(const query::ParsedQuestion& question, Module module, const Settings& settings,
                    const std::optional<int>& k);

// Runs a call. Unknown call -> NotFound; bad arguments -> InvalidRequest.
Evidence execute(const scene::Scene& scene, const ModuleCall& call, const Settings& settings,
                 const ImageReader& images);

// Evidence for the baselines that use no module.
Evidence serialized_graph_evidence(const scene::Scene& scene);
Evidence video_evidence(const scene::Scene& scene, int frames, const ImageReader& images);

// Why the geometry does not determine the question's answer, naming the role
// and the cause: a phrase naming nothing in the graph, several instances no
// qualifier tells apart, a heading from a normal estimated at import. Empty
// when every role is determined; the rules backbone answers only then.
std::string undetermined(const query::ParsedQuestion& question, const scene::Scene& scene);

// The deterministic answer the evidence implies, or null when it does not
// determine one (the rules backbone never guesses). Sets answer_text.
nlohmann::json rules_answer(const query::ParsedQuestion& question, const Evidence& evidence,
                            std::string& answer_text, std::string& why_not);

// The instruction and evidence text sent to a model for the final answer.
std::string model_instruction(const query::ParsedQuestion& question, const scene::Scene& scene,
                              const Evidence& evidence);

// The model's reply as the benchmark's answer: an option letter or a number.
nlohmann::json normalise_reply(const query::ParsedQuestion& question, const std::string& reply);

}  // namespace graft::answer::detail
