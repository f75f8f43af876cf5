#include "request_id.h"

#include <cstdint>
#include <iterator>
#include <random>

namespace graft::server::request_id {

bool acceptable(std::string_view id) {
  if (id.empty() || id.size() > kMaxBytes) return false;
  for (unsigned char c : id) {
    if (c <= 0x20 || c >= 0x7f) return false;
  }
  return true;
}

std::string generate() {
  // One generator per worker thread, seeded from the OS: ids need to be
  // unique, not secret, and a shared generator would need a lock.
  thread_local std::mt19937_64 bits{[] {
    std::random_device device;
    return (static_cast<std::uint64_t>(device()) << 32) ^ device();
  }()};
  static const char kDigits[] = "0123456789abcdef";
  std::string id(32, '0');
  for (int half = 0; half < 2; ++half) {
    std::uint64_t word = bits();
    for (int i = 0; i < 16; ++i, word >>= 4) id[half * 16 + i] = kDigits[word & 15];
  }
  return id;
}

const std::string& assign(httplib::Request& request) {
  // One lookup for the usual cases (no id, or one acceptable id).
  const auto [first, last] = request.headers.equal_range(kHeader);
  if (first != last && std::next(first) == last && acceptable(first->second)) return first->second;
  request.headers.erase(first, last);
  return request.headers.emplace(kHeader, generate())->second;
}

}  // namespace graft::server::request_id
