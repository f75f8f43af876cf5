// Server configuration: config/graft.json parsed and validated, then the
// command line applied on top. Every key of the file is required, and unknown
// keys are refused, so the file is the one place where a default value lives
// and a misspelt key is an error instead of a silently ignored setting.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/json_input.h"
#include "answer/answer.h"
#include "bev/bev.h"
#include "ego/ego.h"
#include "front_door_settings.h"
#include "http/connection_settings.h"
#include "model/model_settings.h"
#include "scene_registry.h"
#include "scene_store_redis.h"
#include "scene_upload.h"

namespace graft::server {

// "limits": what the one JSON reader (json_input) accepts, per origin of the
// bytes. The config file itself is read within json_input's built-in defaults.
struct InputLimits {
  json_input::Limits request_json;  // request bodies
  json_input::Limits model_json;    // model replies and the tool-call arguments in them
  json_input::Limits scene_json;    // scene files (VSI-Bench meta files hold hundreds of scenes)
};

struct Config {
  std::filesystem::path file;  // where it was read from
  // "server", read in two parts by the components that use them.
  ConnectionSettings connection;
  FrontDoorSettings front_door;
  SceneLoadingSettings scene_loading;  // "scenes", "scenes_root", "synonyms": the scene registry's
  // "ego": frame-retrieval defaults (paper Table A1), checked by the ego module
  // itself; requests override them with wire::read_ego_params(body, ego).
  ego::Params ego;
  bev::Settings bev;        // "bev": checked by the BEV module
  answer::Budgets answer;   // "answer": checked by the orchestrator
  // "live", read in three parts.
  UploadSettings uploads;
  SceneStoreSettings scene_store;
  int malloc_arena_max = 0;  // allocator.h; 0 = the C library's default
  model::ModelSettings model;  // "model": the OpenAI-compatible backbone
  InputLimits limits;
  // The document the settings were read from, overrides applied (--print-config).
  nlohmann::json effective;
};

// The worker pool: server.threads plus one worker for every model call that
// may be in flight or queued, so that model calls, however slow, never take
// the workers that cheap routes need.
std::size_t worker_pool_size(const Config& config);

// Parses and validates; throws graft::Error (BadArgument) naming the file,
// the JSON pointer and the problem: "config FILE: /server/port: <problem>".
Config parse_config(const nlohmann::json& document, const std::filesystem::path& file);
Config load_config(const std::filesystem::path& file);
// The file's JSON document, unvalidated; throws graft::Error naming the file.
nlohmann::json read_config_document(const std::filesystem::path& file);

// What the command line asks for. Unset fields keep the config's values.
struct CommandLine {
  std::filesystem::path config_file;
  std::vector<std::filesystem::path> scenes;
  std::string host;
  int port = -1;
  std::vector<std::string> set_flags;  // "section.key=VALUE", applied in order
  bool print_config = false;
  bool help = false;
};

// `graft-server --config FILE --scenes PATH... --host H --port P
//  --set section.key=VALUE... --print-config`.
// Throws graft::Error (BadArgument) naming the bad argument.
CommandLine parse_command_line(int argc, const char* const* argv);
const char* usage();

// The config file (from the command line or the built-in default), then the
// GRAFT__SECTION__KEY variables of `environment`, then --set flags, then
// --host/--port/--scenes; scenes fall back to `sample_dir` when none is given.
Config resolve_config(const CommandLine& command_line, const std::filesystem::path& default_config,
                      const std::filesystem::path& sample_dir,
                      const char* const* environment = nullptr);

}  // namespace graft::server
