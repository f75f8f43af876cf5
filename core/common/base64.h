// Standard base64 (RFC 4648, with '=' padding): how the API returns PNGs
// inside JSON and how images travel to a model in data: URLs.
#pragma once

#include <string>

namespace graft {

std::string base64_encode(const std::string& bytes);

}  // namespace graft
