// Private to the answer module: the calls the rules router makes, running a
// call into its evidence, the rules backbone's answer, and what a model is
// told and how its reply is read.
#pragma once

#include <string>
#include <vector>

#include "answer/answer.h"

namespace graft::answer::detail {

// What a model reads besides the images (model_instruction puts it first);
// `formats` writes a tool's result.
std::string evidence_text(const scene::Scene& scene, const Evidence& evidence, const ModelFormats& formats);

// The call the rules router makes for a parsed question under a module.
// Throws Unparseable when the question lacks what the module needs.
ModuleCall call_for(const query::ParsedQuestion& question, Module module, const Settings& settings,
                    const std::optional<int>& k);

// Runs a call. Unknown object or class -> NotFound; an empty name ->
// json_input::InputError (a tool's: BadArgument) naming the argument.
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

// The deterministic answer the evidence implies, or none when it does not
// determine one (the rules backbone never guesses). Sets answer_text.
Answer rules_answer(const query::ParsedQuestion& question, const Evidence& evidence, std::string& answer_text,
                    std::string& why_not);

// The instruction and evidence text sent to a model for the final answer.
std::string model_instruction(const query::ParsedQuestion& question, const scene::Scene& scene,
                              const Evidence& evidence, const ModelFormats& formats);

// The model's reply as the benchmark's answer: an option letter or a number.
Answer normalise_reply(const query::ParsedQuestion& question, const std::string& reply);

}  // namespace graft::answer::detail
