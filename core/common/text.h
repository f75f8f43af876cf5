// Trimming for the readers of untrusted text (question options, model
// replies, HTTP and upstream header values): one function, with the blank set
// each caller needs named here.
#pragma once

#include <string_view>

namespace graft::text {

// Any C-locale space: what std::isspace accepts.
inline constexpr std::string_view kSpace = " \t\n\v\f\r";
// The tabs and line breaks a reply or a header value may carry.
inline constexpr std::string_view kLineSpace = " \t\r\n";
// HTTP's optional whitespace (RFC 9110 OWS): space and tab only.
inline constexpr std::string_view kHttpSpace = " \t";

// `s` without its leading and trailing characters from `blank`.
inline std::string_view trim(std::string_view s, std::string_view blank = kSpace) {
  const size_t first = s.find_first_not_of(blank);
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(blank) - first + 1);
}

}  // namespace graft::text
