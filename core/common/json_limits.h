// What the bounded reader (json_input.h) shares with code that holds no JSON:
// the limits a document is parsed within, and the refusal every check of input
// throws, parsed or not (a frame that does not follow, an out-of-range
// parameter): where, as a JSON pointer, and why. Public module headers include
// this one; json_input.h, which brings nlohmann, stays behind their .cpp files
// and the edge.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace graft::json_input {

struct Limits {
  int max_depth = 64;                       // nested arrays/objects, the root counting as 1
  size_t max_string_bytes = 1 << 20;        // any string or key
  size_t max_array_items = 1'000'000;       // per array
  size_t max_object_members = 100'000;      // per object
};

// A refusal: where (RFC 6901 pointer, "" for the whole document) and why.
class InputError : public std::runtime_error {
 public:
  InputError(std::string pointer, std::string problem);
  const std::string& pointer() const { return pointer_; }
  const std::string& problem() const { return problem_; }
  // The pointer as people read it: "/" for the whole document.
  std::string where() const { return pointer_.empty() ? "/" : pointer_; }

 private:
  std::string pointer_;
  std::string problem_;
};

// One pointer segment, escaped as RFC 6901 requires ("~" -> "~0", "/" -> "~1").
std::string pointer_append(const std::string& pointer, std::string_view key);

}  // namespace graft::json_input
