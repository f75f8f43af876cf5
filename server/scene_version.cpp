#include "scene_version.h"

#include <openssl/sha.h>

#include <array>

#include "wire/wire.h"

namespace graft::server {

namespace {

std::string short_sha256(std::string_view bytes) {
  std::array<unsigned char, SHA256_DIGEST_LENGTH> digest{};
  SHA256(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), digest.data());
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (int i = 0; i < 8; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 15]);
  }
  return hex;
}

}  // namespace

std::string content_hash(const scene::Scene& scene) { return short_sha256(wire::to_json(scene).dump()); }

std::string chained_hash(const std::string& previous, std::string_view appended) {
  std::string bytes = previous;
  bytes.push_back('\n');
  bytes.append(appended);
  return short_sha256(bytes);
}

}  // namespace graft::server
