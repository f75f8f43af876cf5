// Settings from outside the config file: `--set section.key=VALUE` flags and
// GRAFT__SECTION__KEY environment variables, applied onto the config document
// before it is validated, so an override is checked exactly like the file.
// Double underscores keep settings apart from variables such as
// GRAFT_MODEL_API_KEY that hold secrets.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace graft::server {

struct ConfigOverride {
  std::vector<std::string> path;  // e.g. {"model", "base_url"}
  std::string value;              // JSON when it parses as JSON, a string otherwise
  std::string origin;             // "--set model.base_url" or "GRAFT__MODEL__BASE_URL"
};

// `section.key=VALUE`; throws graft::Error (BadArgument) when malformed.
ConfigOverride parse_set_flag(const std::string& assignment);

// Every GRAFT__SECTION__KEY variable of `environment` (a null-terminated
// array like `environ`), in order; names are lower-cased into keys.
std::vector<ConfigOverride> overrides_from_environment(const char* const* environment);

// Applies the overrides in order. Each must name a setting the document
// already has (every setting is in the file), else graft::Error naming it.
void apply_overrides(nlohmann::json& document, const std::vector<ConfigOverride>& overrides);

// The document with secret values replaced by "***", for --print-config:
// settings whose name ends in key(s), token, secret or password.
nlohmann::json masked_for_print(const nlohmann::json& document);

}  // namespace graft::server
