#include "config.h"

#include <fstream>
#include <sstream>

#include "allocator.h"
#include "common/error.h"
#include "config_overrides.h"
#include "wire/wire.h"

namespace graft::server {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void config_error(const fs::path& file, const std::string& path,
                               const std::string& problem) {
  throw Error(ErrorKind::BadArgument,
              "config " + file.string() + ": " + (path.empty() ? "/" : path) + ": " + problem);
}

// The ego module owns these parameters' names, types and ranges.
ego::Params read_ego(SettingsSection s) {
  const ego::Params defaults;
  const json_input::Reader& values = s.require_all(wire::to_json(defaults));
  s.finish();
  return wire::read_ego_params(values, defaults);
}

// One origin's limits for json_input::parse.
json_input::Limits read_json_limits(SettingsSection s) {
  json_input::Limits l;
  l.max_depth = static_cast<int>(s.integer("max_depth", 2, 100000));
  l.max_string_bytes = static_cast<std::size_t>(s.integer("max_string_bytes", 1, 1LL << 30));
  l.max_array_items = static_cast<std::size_t>(s.integer("max_array_items", 1, 1LL << 30));
  l.max_object_members = static_cast<std::size_t>(s.integer("max_object_members", 1, 1LL << 30));
  s.finish();
  return l;
}

InputLimits read_limits(SettingsSection s) {
  InputLimits l;
  l.request_json = read_json_limits(s.object("request_json"));
  l.model_json = read_json_limits(s.object("model_json"));
  l.scene_json = read_json_limits(s.object("scene_json"));
  s.finish();
  return l;
}

// The uploads, the scene store (given the uploads' largest scene) and the
// allocator read their parts in that order, so that of two mistakes the one
// named is the one met first in it; the data folder is looked at last.
void read_live(SettingsSection s, const fs::path& config_folder, Config& config) {
  config.uploads = read_upload_settings(s, config_folder);
  config.scene_store = read_scene_store_settings(s, config.uploads.max_scene_bytes);
  config.malloc_arena_max = read_malloc_arena_max(s);
  s.finish();
  finish_upload_settings(s, config.uploads);
}

// A value that follows a flag, e.g. the H of `--host H`.
std::string flag_value(int argc, const char* const* argv, int& i) {
  const std::string flag = argv[i];
  if (i + 1 >= argc || std::string(argv[i + 1]).rfind("--", 0) == 0)
    throw Error(ErrorKind::BadArgument, "command line: " + flag + " needs a value");
  return argv[++i];
}

}  // namespace

Config parse_config(const json& document, const fs::path& file) {
  try {
    SettingsSection root{json_input::Reader(document)};
    Config config;
    config.file = file;
    SettingsSection server = root.object("server");
    config.connection = read_connection_settings(server);
    config.front_door = read_front_door_settings(server, file.parent_path());
    server.finish();
    config.scene_loading = read_scene_loading_settings(root, file.parent_path());
    config.ego = read_ego(root.object("ego"));
    config.bev = wire::read_bev_settings(root.module_section("bev"));
    config.answer = wire::read_budgets(root.module_section("answer"));
    read_live(root.object("live"), file.parent_path(), config);
    SettingsSection model = root.object("model");
    config.model = model::read_model_settings(model);
    const model::ClientConfig& client = config.model.client;
    if (client.attempt_timeout_s > client.timeout_s)
      model.fail("attempt_timeout_s", "must be at most model.timeout_s (" + json(client.timeout_s).dump() +
                                          "): one attempt cannot outlast the call it is part of");
    model.finish();
    config.limits = read_limits(root.object("limits"));
    root.finish();
    return config;
  } catch (const json_input::InputError& e) {
    config_error(file, e.pointer(), e.problem());
  }
}

std::size_t worker_pool_size(const Config& config) {
  return static_cast<std::size_t>(config.connection.threads) +
         static_cast<std::size_t>(config.model.max_concurrent) +
         static_cast<std::size_t>(config.model.max_queue);
}

Config load_config(const fs::path& file) { return parse_config(read_config_document(file), file); }

json read_config_document(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) config_error(file, "", "cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  json document;
  try {
    document = json_input::parse(text.str());  // the built-in limits: the file sets the others
  } catch (const json_input::InputError& e) {
    config_error(file, e.pointer(), e.problem());
  }
  return document;
}

CommandLine parse_command_line(int argc, const char* const* argv) {
  CommandLine cl;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      cl.help = true;
    } else if (arg == "--config") {
      cl.config_file = flag_value(argc, argv, i);
    } else if (arg == "--host") {
      cl.host = flag_value(argc, argv, i);
    } else if (arg == "--port") {
      const std::string value = flag_value(argc, argv, i);
      size_t used = 0;
      int port = -1;
      try {
        port = std::stoi(value, &used);
      } catch (const std::exception&) {
      }
      if (used != value.size() || port < 0 || port > 65535)
        throw Error(ErrorKind::BadArgument,
                    "command line: --port must be an integer in [0, 65535], got '" + value + "'");
      cl.port = port;
    } else if (arg == "--set") {
      cl.set_flags.push_back(flag_value(argc, argv, i));
    } else if (arg == "--print-config") {
      cl.print_config = true;
    } else if (arg == "--scenes") {
      // Takes every following argument up to the next flag.
      const size_t before = cl.scenes.size();
      while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) {
        cl.scenes.emplace_back(argv[++i]);
      }
      if (cl.scenes.size() == before)
        throw Error(ErrorKind::BadArgument, "command line: --scenes needs at least one path");
    } else {
      throw Error(ErrorKind::BadArgument, "command line: unknown argument '" + arg + "'");
    }
  }
  return cl;
}

const char* usage() {
  return "usage: graft-server [--config FILE] [--scenes PATH...] [--host H] [--port P]\n"
         "  --config FILE   settings (default: the project's config/graft.json)\n"
         "  --scenes PATH.. scene files or folders of *.json scene files\n"
         "                  (default: the config's \"scenes\", else the bundled sample)\n"
         "  --host H        address to listen on (overrides server.host)\n"
         "  --port P        port to listen on, 0 for any free one (overrides server.port)\n"
         "  --set S.K=V     override setting S.K (JSON value, else a string); also from the\n"
         "                  environment as GRAFT__S__K=V (flags win over the environment)\n"
         "  --print-config  print the effective settings, secrets masked, and exit\n";
}

Config resolve_config(const CommandLine& command_line, const fs::path& default_config,
                      const fs::path& sample_dir, const char* const* environment) {
  const fs::path file = command_line.config_file.empty() ? default_config : command_line.config_file;
  json document = read_config_document(file);
  apply_overrides(document, overrides_from_environment(environment));
  std::vector<ConfigOverride> flags;
  for (const std::string& assignment : command_line.set_flags)
    flags.push_back(parse_set_flag(assignment));
  apply_overrides(document, flags);
  Config config = parse_config(document, file);
  config.effective = std::move(document);
  std::vector<fs::path>& scenes = config.scene_loading.scenes;
  if (!command_line.scenes.empty()) scenes = command_line.scenes;
  if (scenes.empty()) scenes = {sample_dir};
  if (!command_line.host.empty()) config.connection.host = command_line.host;
  if (command_line.port >= 0) config.connection.port = command_line.port;
  return config;
}

}  // namespace graft::server
