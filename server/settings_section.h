// One JSON object of the config file, as the component that owns it reads it:
// every key read is required, finish() refuses the keys nobody asked for, and
// every refusal is a json_input::InputError with the key's JSON pointer (the
// config names the file). Each server component reads its own part of a
// section through one of these (the connection layer and the front door share
// "server", the uploads and the scene store share "live").
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/json_input.h"

namespace graft::server {

class SettingsSection {
 public:
  explicit SettingsSection(json_input::Reader reader);

  SettingsSection object(const std::string& key) { return SettingsSection(get(key)); }

  std::string text(const std::string& key) { return get(key).nonempty_string(); }
  std::string text_or_empty(const std::string& key) { return get(key).string(); }
  // Non-empty strings, each of which `valid` accepts (else `expected` names what it must be).
  std::vector<std::string> texts(const std::string& key, bool (*valid)(const std::string&), const char* expected);
  bool flag(const std::string& key) { return get(key).boolean(); }
  long long integer(const std::string& key, long long min, long long max) { return get(key).integer(min, max); }
  double number(const std::string& key, double min, double max) { return get(key).number_in(min, max); }
  std::vector<std::filesystem::path> paths(const std::string& key);
  std::map<std::string, std::string> string_map(const std::string& key);

  // A section that a core module reads and checks itself (every key, no others).
  json_input::Reader module_section(const std::string& key) { return get(key); }
  // For sections that a module reads itself: the keys must all be there.
  const json_input::Reader& require_all(const nlohmann::json& keys);

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const;
  void finish() const;

 private:
  json_input::Reader get(const std::string& key);

  json_input::Reader reader_;
  std::set<std::string> read_;
};

// A path from the config file: relative ones are taken from the file's folder, "" stays "".
std::filesystem::path config_relative(const std::filesystem::path& path, const std::filesystem::path& config_folder);

}  // namespace graft::server
