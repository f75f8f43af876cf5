#include "settings_section.h"

#include <string_view>

namespace graft::server {

SettingsSection::SettingsSection(json_input::Reader reader) : reader_(std::move(reader)) { reader_.expect_object(); }

std::vector<std::string> SettingsSection::texts(const std::string& key, bool (*valid)(const std::string&),
                                                const char* expected) {
  std::vector<std::string> out;
  for (const json_input::Reader& item : get(key).items()) {
    out.push_back(item.nonempty_string());
    if (!valid(out.back())) item.fail(std::string("must be ") + expected + ", got '" + out.back() + "'");
  }
  return out;
}

std::vector<std::filesystem::path> SettingsSection::paths(const std::string& key) {
  std::vector<std::filesystem::path> out;
  for (const json_input::Reader& item : get(key).items()) out.emplace_back(item.nonempty_string());
  return out;
}

std::map<std::string, std::string> SettingsSection::string_map(const std::string& key) {
  std::map<std::string, std::string> out;
  for (const auto& [alias, canonical] : get(key).members()) out[alias] = canonical.nonempty_string();
  return out;
}

const json_input::Reader& SettingsSection::require_all(const nlohmann::json& keys) {
  for (const auto& [key, unused] : keys.items()) get(key);
  return reader_;
}

void SettingsSection::fail(const std::string& key, const std::string& problem) const {
  throw json_input::InputError(json_input::pointer_append(reader_.pointer(), key), problem);
}

void SettingsSection::finish() const {
  reader_.allow_only(std::vector<std::string_view>(read_.begin(), read_.end()));
}

json_input::Reader SettingsSection::get(const std::string& key) {
  read_.insert(key);
  return reader_.field(key);
}

std::filesystem::path config_relative(const std::filesystem::path& path, const std::filesystem::path& config_folder) {
  return path.empty() || path.is_absolute() ? path : config_folder / path;
}

}  // namespace graft::server
