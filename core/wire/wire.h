// The wire layer: every JSON reader and writer of the core's types, so the
// modules compute on typed values and JSON exists only at the edge. Included
// by the server, the clients and the tests; core modules never include it.
// Writers are to_json overloads (with the scene where a view names its
// frames or instances); readers are read_<what> over the one bounded reader,
// throwing json_input::InputError with the pointer of the value at fault.
#pragma once

#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "answer/answer.h"
#include "bev/bev.h"
#include "common/error.h"
#include "common/json_input.h"
#include "ego/ego.h"
#include "metrics/metrics.h"
#include "metrics/scanqa_metrics.h"
#include "metrics/scoring_rules.h"
#include "query/query.h"
#include "scene/scene.h"
#include "tools/tools.h"

namespace graft::wire {

// --------------------------------------------------------------- errors --

// An error's details as a JSON object (an error body's "details"); JSON text
// is written as the value it holds.
nlohmann::json to_json(const Details& details);
nlohmann::json to_json(const DetailValue& value);

// ---------------------------------------------------------------- scene --

// The native format's document (graft.scene/1) of a scene: its reply, the
// text its version hash is taken of, the files the sample generator writes.
nlohmann::json to_json(const scene::Scene& scene);
// How the scene's objects were obtained ({"setting", "detector", "parameters"}).
nlohmann::json to_json(const scene::Perception& perception);
// A file that did not load ({"file", "json_path", "problem"[, "line"]}).
nlohmann::json to_json(const scene::LoadFailure& failure);

// ---------------------------------------------------------------- tools --

// The tool names, and their definitions in the OpenAI function-calling format
// ([{"type":"function","function":{"name","description","parameters"}}]).
const std::vector<std::string>& tool_names();
nlohmann::json tool_definitions();

// The JSON Schema pieces those definitions are built from, for other tool
// surfaces (the MCP endpoint) to describe their arguments the same way:
// a non-empty string, and a closed object with the given required keys.
nlohmann::json string_property(const std::string& description);
nlohmann::json object_schema(nlohmann::json properties, nlohmann::json required);

// A tool's JSON arguments, checked against its definition, as its typed call.
// Unknown tool -> NotFound; wrong or missing arguments -> BadArgument naming
// the tool and the field (details "tool", "field").
tools::ToolCall read_tool_call(const std::string& tool, const json_input::Reader& arguments);
// read_tool_call, then the tool.
// Unknown tool -> NotFound; wrong or missing arguments -> BadArgument naming the field.
tools::ToolResult call_tool(const scene::Scene& scene, const std::string& tool, const nlohmann::json& arguments);
// The JSON view of a result (the tool routes' "result", a model's evidence).
nlohmann::json to_json(const tools::ToolResult& result);
// to_json(call_tool(...)).
nlohmann::json run_tool(const scene::Scene& scene, const std::string& tool, const nlohmann::json& arguments);

// ------------------------------------------------------------------ bev --

// The server config's "bev" section: every key required, no others.
bev::Settings read_bev_settings(const json_input::Reader& section);
nlohmann::json to_json(const bev::Settings& settings);

// The one reading of a BEV request, for the HTTP routes and the orchestrator's
// module calls alike (the caller makes a refusal a 400 for a client, a 502 for
// a model). "facing_mode" is "toward" (the default) or "back_to".
bev::RelativeDirectionRequest read_relative_direction_request(const json_input::Reader& body,
                                                              const bev::CanvasSize& canvas);
bev::RouteRequest read_route_request(const json_input::Reader& body, const bev::CanvasSize& canvas);

// The views of the results (the image bytes are added by the caller).
nlohmann::json to_json(const bev::RelativeDirectionResult& result);
nlohmann::json to_json(const bev::RouteResult& result);

// ------------------------------------------------------------------ ego --

// `base` with the keys of `overrides` replaced (the JSON object a request
// sends as "params", or the config's "ego" section; null means none).
// "dedup_window" is in [0, kMaxEgoCount], "k" in [1, kMaxEgoCount].
constexpr long long kMaxEgoCount = std::numeric_limits<int>::max();
ego::Params read_ego_params(const json_input::Reader& overrides, const ego::Params& base);
// A request body's "params" over `base`, then its top-level "k" (in
// [1, kMaxRequestedFrames]; checked against the frame count where frames are ranked).
constexpr long long kMaxRequestedFrames = 1000000;
ego::Params read_ego_request_params(const json_input::Reader& body, const ego::Params& base);
nlohmann::json to_json(const ego::Params& params);

nlohmann::json to_json(const ego::ViewScore& view);
nlohmann::json to_json(const scene::Scene& scene, const ego::Ranking& ranking);
nlohmann::json to_json(const scene::Scene& scene, const ego::AppearanceOrder& order);

// Frame metadata (index, timestamp, pose, intrinsics, image, position) for
// frames [offset, offset + limit), in the native scene format's encoding.
// Throws BadArgument for a scene without frames, a negative offset or a
// limit outside [1, kMaxFramesPage] (bounded replies).
constexpr long kMaxFramesPage = 1000;
nlohmann::json frames_page(const scene::Scene& scene, long offset, long limit);

// ---------------------------------------------------------------- query --

// A parsed question as API evidence shows it: family, roles, options, notes.
nlohmann::json to_json(const query::Mention& mention);
nlohmann::json to_json(const query::ParsedQuestion& question);

// --------------------------------------------------------------- answer --

// The definitions of every module call (the tools, the two BEV renders, the
// ego frames, the appearance order), in the OpenAI function-calling format.
nlohmann::json module_call_definitions();
// A model's function call as the typed call it names, the one reading of
// model routing. Unknown name -> NotFound; arguments not an object, unknown
// fields, wrong types -> json_input::InputError or BadArgument naming them.
answer::ModuleCall read_module_call(const std::string& name, const json_input::Reader& arguments,
                                    const answer::Settings& settings);
// The arguments of a call (as the rules router built it).
nlohmann::json to_json(const answer::ModuleCall& call);
// The result of a call, as the reply's evidence.result carries it.
nlohmann::json to_json(const scene::Scene& scene, const answer::Evidence& evidence);
// The /v1/answer reply (without the scene id); `include_evidence` adds the
// call, its result, the image count and the parsed question.
nlohmann::json to_json(const scene::Scene& scene, const answer::AnswerResult& result, bool include_evidence);

// The server config's "answer" section: every key required, no others.
answer::Budgets read_budgets(const json_input::Reader& section);
nlohmann::json to_json(const answer::Budgets& budgets);

// The formats the orchestrator speaks to a model in: these definitions,
// read_module_call and the result views, serialized.
std::shared_ptr<const answer::ModelFormats> model_formats();

// -------------------------------------------------------------- metrics --

// {"tasks": [{"task", "score", "questions", "answered", "coverage", "precision", "variants"?}],
//  "overall", "questions", "answered"}
nlohmann::json to_json(const metrics::Scoreboard& board);
// The metric keys lmms-eval's vsibench task writes, each task's score as
// `scale` * its 0..1 value (scale 1: lmms-eval's 0-1; 100: percent):
// "<task>_accuracy" for multiple choice, "<task>_mra" for numeric answers,
// "vsibench_overall" the mean of the tasks present.
nlohmann::json lmms_eval_metrics(const metrics::Scoreboard& board, double scale);
// {"BLEU-1".."BLEU-4", "METEOR", "ROUGE-L", "CIDEr", "METEOR_stages"}
nlohmann::json to_json(const metrics::CaptionScores& scores);
// {"questions", "Top1 (EM)", "Top10 (EM)", "Top1 (F-value)", "EM-R",
//  "BLEU-1".."CIDEr", "METEOR_stages", "classes": {...}}
nlohmann::json to_json(const metrics::ScanqaReport& report);
// {"name", "version", "reference"}
nlohmann::json to_json(const metrics::ScoringRule& rule);

}  // namespace graft::wire
