// The front door's part of the config's "server" section (front_door.h):
// the keys, the exposure rule, the admin routes' body limit and deadline,
// CORS and the Host allow-list.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "settings_section.h"

namespace graft::server {

// The front door's part of the config's "server" section.
struct FrontDoorSettings {
  // Inbound API keys (api_keys.h): the NAME of the variable holding a
  // comma-separated list, and a file of one key per line; "" = not used.
  std::string api_keys_env;
  std::string api_keys_file;
  // Serve on an address other than loopback without keys (check_exposure).
  bool allow_unauthenticated = false;
  // Admin keys (scene writes and reload), read like the API keys; none = writes refused (403).
  std::string admin_keys_env;
  std::string admin_keys_file;
  std::size_t admin_body_limit_bytes = 0;  // for admin routes instead of server.body_limit_bytes
  int admin_read_timeout_s = 0;            // for admin routes instead of server.read_timeout_s
  std::vector<std::string> cors_allowed_origins;  // cors.h; empty = no CORS
  std::vector<std::string> allowed_hosts;         // host_check.h; empty = any (loopback names on loopback)
};

// Reads the front door's keys of `server` (the connection layer reads the
// others); relative key files are taken from `config_folder`.
FrontDoorSettings read_front_door_settings(SettingsSection& server, const std::filesystem::path& config_folder);

}  // namespace graft::server
