#include "config_overrides.h"

#include <cctype>

#include "common/error.h"
#include "common/json_input.h"

namespace graft::server {
using nlohmann::json;

namespace {

constexpr std::string_view kEnvironmentPrefix = "GRAFT__";

[[noreturn]] void override_error(const std::string& origin, const std::string& problem) {
  throw Error(ErrorKind::BadArgument, "config override " + origin + ": " + problem);
}

std::string dotted(const std::vector<std::string>& path) {
  std::string out;
  for (const std::string& part : path) out += (out.empty() ? "" : ".") + part;
  return out;
}

// Splits on `separator`; every part must be non-empty.
std::vector<std::string> split_path(std::string_view text, std::string_view separator,
                                    const std::string& origin) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(separator, start);
    const std::string_view part =
        text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    if (part.empty()) override_error(origin, "the setting name has an empty part");
    parts.emplace_back(part);
    if (end == std::string_view::npos) break;
    start = end + separator.size();
  }
  return parts;
}

json value_of(const std::string& text) {
  try {
    return json_input::parse(text);
  } catch (const json_input::InputError&) {
    return text;  // not JSON: the text itself, e.g. a URL
  }
}

// By suffix, so "api_key" and "api_keys" are secrets but "api_key_env" (the
// variable's name) and a synonym such as "keyboard" are not.
bool names_a_secret(const std::string& key) {
  for (std::string_view suffix : {"key", "keys", "token", "secret", "password"})
    if (key.size() >= suffix.size() &&
        key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return true;
  return false;
}

}  // namespace

ConfigOverride parse_set_flag(const std::string& assignment) {
  const size_t equals = assignment.find('=');
  const std::string origin = "--set " + assignment.substr(0, equals);
  if (equals == std::string::npos) override_error(origin, "expected section.key=VALUE");
  return {split_path(std::string_view(assignment).substr(0, equals), ".", origin),
          assignment.substr(equals + 1), origin};
}

std::vector<ConfigOverride> overrides_from_environment(const char* const* environment) {
  std::vector<ConfigOverride> out;
  for (const char* const* entry = environment; entry && *entry; ++entry) {
    const std::string_view text(*entry);
    if (text.substr(0, kEnvironmentPrefix.size()) != kEnvironmentPrefix) continue;
    const size_t equals = text.find('=');
    const std::string name(text.substr(0, equals));
    std::string lowered(name.substr(kEnvironmentPrefix.size()));
    for (char& c : lowered) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    out.push_back({split_path(lowered, "__", name),
                   equals == std::string_view::npos ? "" : std::string(text.substr(equals + 1)),
                   name});
  }
  return out;
}

void apply_overrides(json& document, const std::vector<ConfigOverride>& overrides) {
  for (const ConfigOverride& o : overrides) {
    json* target = &document;
    for (const std::string& key : o.path) {
      if (!target->is_object() || !target->contains(key))
        override_error(o.origin, "there is no setting '" + dotted(o.path) + "'");
      target = &(*target)[key];
    }
    *target = value_of(o.value);
  }
}

json masked_for_print(const json& document) {
  json out = document;
  for (auto& [section, settings] : out.items()) {
    if (section == "synonyms" || !settings.is_object()) continue;  // names, never secrets
    for (auto& [key, value] : settings.items())
      if (names_a_secret(key) && !value.is_null()) value = "***";
  }
  return out;
}

}  // namespace graft::server
