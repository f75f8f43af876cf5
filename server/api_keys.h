// Inbound API keys. The keys come from the environment variable named by
// server.api_keys_env (comma-separated) and from the file server.api_keys_file
// (one per line); blank entries and the space around keys are ignored. Only
// SHA-256 digests are kept, and a presented key is checked against every one
// of them in constant time: the time taken depends on the presented key's own
// length, never on how much of it matches or on the configured keys' lengths.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace graft::server {

class ApiKeys {
 public:
  ApiKeys() = default;

  // Throws graft::Error (BadArgument) naming the variable or the file (and
  // the line), never the key: an unreadable file, or a key that holds a byte
  // other than visible ASCII or a comma (a Bearer token could not carry it).
  // `env_name` or `file` empty: that source is not used; a variable that is
  // unset or empty holds no keys.
  static ApiKeys load(const std::string& env_name, const std::filesystem::path& file);

  bool empty() const { return digests_.empty(); }
  std::size_t size() const { return digests_.size(); }

  // True when `presented` is one of the keys; compares with all of them.
  bool accepts(std::string_view presented) const;

 private:
  using Digest = std::array<unsigned char, 32>;
  void add(std::string_view key, const std::string& where);
  std::vector<Digest> digests_;
};

// The token of an `Authorization: Bearer <token>` header value (scheme
// case-insensitive), or nothing for another scheme or a malformed value.
std::optional<std::string_view> bearer_token(std::string_view authorization);

}  // namespace graft::server
