// Server configuration: config/graft.json parsed and validated, then the
// command line applied on top. Every key of the file is required, and unknown
// keys are refused, so the file is the one place where a default value lives
// and a misspelt key is an error instead of a silently ignored setting.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/json_input.h"
#include "answer/answer.h"
#include "bev/bev.h"
#include "ego/ego.h"
#include "front_door_settings.h"
#include "http/connection_settings.h"

namespace graft::server {

// "model": the OpenAI-compatible backbone.
struct ModelSettings {
  std::string base_url;     // e.g. http://127.0.0.1:8000/v1
  std::string model;
  std::string api_key_env;  // name of the environment variable holding the key
  double timeout_s = 0;          // the whole call: time queued at the gate, retries and waits included
  double attempt_timeout_s = 0;  // one HTTP attempt (the call deadline still bounds it)
  int retries = 0;
  int max_images = 0;
  std::string dialect;           // model/dialect.h: openai | openai-reasoning | vllm | llama.cpp | ollama
  int max_tokens = 0;            // completion tokens asked for per call
  int context_tokens = 0;        // ollama: options.num_ctx per call; 0 = the server's own context
  bool tool_calls = true;        // tools offered as tools; false: routing by a JSON-in-text prompt
  bool check_ready = false;      // /ready also asks the model server for its models
  double check_interval_s = 0;   // how often that is asked (each ask within it)
  int max_concurrent = 0;        // model calls in flight at once
  int max_queue = 0;             // calls waiting for a place; beyond them 429
  double connect_timeout_s = 0;  // to open the connection (within the attempt)
  double backoff_base_s = 0;     // our own wait before the first retry, doubled per retry
  double backoff_max_s = 0;      // the cap of our own wait (a server's Retry-After is waited as sent)
  std::size_t max_reply_bytes = 0;  // a longer reply body is a 502
};

// "live": scenes changed while serving (scene_registry.h).
struct LiveSettings {
  // Where uploaded scenes and appended frame images are stored, one folder per
  // version; "" = a graft-scenes folder in the system's temporary directory.
  std::filesystem::path data_dir;
  std::uintmax_t max_scene_bytes = 0;  // one scene's files together
  // Where the API's scenes live: "local" (this process) or "redis" (shared by
  // every replica, scene_store_redis.h), at redis_url with the password in
  // the environment variable redis_password_env ("" = none).
  std::string store;
  std::string redis_url;
  std::string redis_password_env;
  bool require_store = false;          // /ready waits for the store's first read
  bool ready_while_store_down = true;  // false: /ready is 503 while the store is down
  double resync_s = 0;                 // full comparison with the store
  double store_timeout_s = 0;          // connect and each command
  double reconnect_max_s = 0;          // the reconnect backoff's cap
  int malloc_arena_max = 0;            // allocator.h; 0 = the C library's default
};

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
  // Scene files or folders; relative ones are resolved against the config
  // file's folder. Empty: the bundled sample scene.
  std::vector<std::filesystem::path> scenes;
  // Where a configured manifest may reach (scene_manifest.h); empty: its own folder.
  std::filesystem::path scenes_root;
  std::map<std::string, std::string> synonyms;  // alias -> canonical class name
  // "ego": frame-retrieval defaults (paper Table A1), checked by the ego module
  // itself; requests override them with wire::read_ego_params(body, ego).
  ego::Params ego;
  bev::Settings bev;        // "bev": checked by the BEV module
  answer::Budgets answer;   // "answer": checked by the orchestrator
  LiveSettings live;
  ModelSettings model;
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
