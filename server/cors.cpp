#include "cors.h"

#include <algorithm>


namespace graft::server {

namespace {

// Browsers cache a preflight for at most this long (Chromium caps it at 2 h).
constexpr const char* kMaxAgeSeconds = "600";

}  // namespace

bool is_cors_origin(const std::string& origin) {
  std::size_t start = 0;
  if (origin.rfind("http://", 0) == 0) start = 7;
  else if (origin.rfind("https://", 0) == 0) start = 8;
  else return false;
  if (origin.size() == start) return false;
  for (std::size_t i = start; i < origin.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(origin[i]);
    if (c <= 0x20 || c >= 0x7f || c == '/' || c == '?' || c == '#' || c == '*' || c == ',') return false;
  }
  return true;
}

const std::string* CorsPolicy::listed_origin(const httplib::Request& request) const {
  if (origins_.empty() || request.get_header_value_count("Origin") != 1) return nullptr;
  const std::string origin = request.get_header_value("Origin");
  const auto it = std::find(origins_.begin(), origins_.end(), origin);
  return it == origins_.end() ? nullptr : &*it;
}

void CorsPolicy::add_headers(const httplib::Request& request, httplib::Response& response) const {
  if (origins_.empty()) return;
  // The reply depends on Origin whether or not this one is listed: caches must
  // not hand one origin's reply to another.
  response.set_header("Vary", "Origin");
  const std::string* origin = listed_origin(request);
  if (!origin) return;
  response.set_header("Access-Control-Allow-Origin", *origin);
  response.set_header("Access-Control-Expose-Headers", "X-Request-Id, Retry-After");
}

void CorsPolicy::add_preflight_headers(const httplib::Request& request, const std::string& methods,
                                       httplib::Response& response) const {
  if (!listed_origin(request) || !request.has_header("Access-Control-Request-Method")) return;
  response.set_header("Access-Control-Allow-Methods", methods);
  response.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type, X-Request-Id");
  response.set_header("Access-Control-Max-Age", kMaxAgeSeconds);
}

}  // namespace graft::server
