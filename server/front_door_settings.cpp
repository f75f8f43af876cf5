#include "front_door_settings.h"

#include "cors.h"
#include "host_check.h"

namespace graft::server {

FrontDoorSettings read_front_door_settings(SettingsSection& s, const std::filesystem::path& config_folder) {
  FrontDoorSettings f;
  f.api_keys_env = s.text_or_empty("api_keys_env");
  f.api_keys_file = config_relative(s.text_or_empty("api_keys_file"), config_folder).string();
  f.allow_unauthenticated = s.flag("allow_unauthenticated");
  f.admin_keys_env = s.text_or_empty("admin_keys_env");
  f.admin_keys_file = config_relative(s.text_or_empty("admin_keys_file"), config_folder).string();
  f.admin_body_limit_bytes = static_cast<std::size_t>(s.integer("admin_body_limit_bytes", 1024, 1LL << 40));
  f.admin_read_timeout_s = static_cast<int>(s.integer("admin_read_timeout_s", 1, 86400));
  f.cors_allowed_origins = s.texts("cors_allowed_origins", is_cors_origin,
                                   "an origin: http(s)://host[:port], no path or wildcard");
  f.allowed_hosts = s.texts("allowed_hosts", is_host_entry,
                            "\"*\" or a host name or address without port, path or space");
  return f;
}

}  // namespace graft::server
