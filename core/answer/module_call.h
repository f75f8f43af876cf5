// Private to the answer module: one call into one module, and the evidence it
// returns. The rules router builds the call from the parsed question; the
// model router receives it as a function call. Either way it runs here.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "answer/answer.h"

namespace graft::answer::detail {

struct ModuleCall {
  std::string name;  // a tool name, or bev_relative_direction, bev_route, ego_frames, appearance_order
  nlohmann::json arguments = nlohmann::json::object();
};

struct Evidence {
  Module module = Module::Tools;
  ModuleCall call;
  nlohmann::json data = nlohmann::json::object();  // the module's JSON result
  std::vector<ModelImage> images;                  // BEV render or frames, in order
  std::string model_text;                          // what the model reads besides the images
};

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
std::string model_instruction(const query::ParsedQuestion& question, const Evidence& evidence);

// The model's reply as the benchmark's answer: an option letter or a number.
nlohmann::json normalise_reply(const query::ParsedQuestion& question, const std::string& reply);

}  // namespace graft::answer::detail
