#include "api_keys.h"

#include <openssl/crypto.h>
#include <openssl/sha.h>

#include <cctype>
#include <cstdlib>
#include <fstream>

#include "common/error.h"
#include "common/text.h"

namespace graft::server {

namespace {

[[noreturn]] void key_error(const std::string& where, const std::string& problem) {
  throw Error(ErrorKind::BadArgument, "inbound API keys: " + where + ": " + problem);
}

bool is_key_byte(unsigned char c) { return c > 0x20 && c < 0x7f && c != ','; }

}  // namespace

void ApiKeys::add(std::string_view key, const std::string& where) {
  key = text::trim(key);
  if (key.empty()) return;
  for (unsigned char c : key) {
    if (!is_key_byte(c))
      key_error(where, "a key may hold only visible ASCII without commas (a Bearer token carries no other byte)");
  }
  Digest digest;
  SHA256(reinterpret_cast<const unsigned char*>(key.data()), key.size(), digest.data());
  digests_.push_back(digest);
}

ApiKeys ApiKeys::load(const std::string& env_name, const std::filesystem::path& file) {
  ApiKeys keys;
  if (!env_name.empty()) {
    const char* value = std::getenv(env_name.c_str());
    std::string_view list = value ? value : "";
    std::size_t index = 0;
    while (true) {
      const std::size_t comma = list.find(',');
      keys.add(list.substr(0, comma),
               "the variable " + env_name + " (server.api_keys_env), key " + std::to_string(++index));
      if (comma == std::string_view::npos) break;
      list.remove_prefix(comma + 1);
    }
  }
  if (!file.empty()) {
    std::ifstream in(file, std::ios::binary);
    if (!in) key_error(file.string() + " (server.api_keys_file)", "cannot open the file");
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number)
      keys.add(line, file.string() + " (server.api_keys_file), line " + std::to_string(number));
    if (in.bad()) key_error(file.string() + " (server.api_keys_file)", "cannot read the file");
  }
  return keys;
}

bool ApiKeys::accepts(std::string_view presented) const {
  Digest digest;
  SHA256(reinterpret_cast<const unsigned char*>(presented.data()), presented.size(), digest.data());
  // No early exit: every configured key is compared, each in constant time.
  bool match = false;
  for (const Digest& key : digests_) match |= CRYPTO_memcmp(key.data(), digest.data(), digest.size()) == 0;
  return match;
}

std::optional<std::string_view> bearer_token(std::string_view authorization) {
  constexpr std::string_view kScheme = "bearer";
  const std::string_view value = text::trim(authorization, text::kHttpSpace);
  if (value.size() <= kScheme.size() + 1) return std::nullopt;
  for (std::size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(value[i])) != kScheme[i]) return std::nullopt;
  }
  if (value[kScheme.size()] != ' ') return std::nullopt;
  const std::string_view token = text::trim(value.substr(kScheme.size()), text::kHttpSpace);
  if (token.empty() || token.find_first_of(" \t") != std::string_view::npos) return std::nullopt;
  return token;
}

}  // namespace graft::server
