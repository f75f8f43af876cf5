// The one reader for JSON that enters the process: request bodies, tool
// arguments a model chose, model replies, scene and config files.
//
// parse() builds a value iteratively and refuses, before building, anything
// deeper or larger than its Limits, so no later copy, comparison or dump of the
// value can recurse deeper than Limits::max_depth. Reader then reads fields by
// name with one set of messages, each carrying the JSON pointer of the value at
// fault. Both throw InputError; each edge decides what a refusal means for the
// sender (a client's 400, a model's 502, a scene file under `failed`, a config
// that stops start-up).
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/json_limits.h"  // Limits, InputError, pointer_append

namespace graft::json_input {

// Parses a whole document within limits; syntax errors, overflowing numbers
// (1e400), and values beyond a limit all throw InputError.
nlohmann::json parse(std::string_view text, const Limits& limits = {});

// Typed, validating view of one value of a parsed document. `null` is treated
// as absent everywhere, as OpenAI's API does for optional fields.
class Reader {
 public:
  explicit Reader(const nlohmann::json& value, std::string pointer = "")
      : value_(&value), pointer_(std::move(pointer)) {}
  // A view of a temporary would dangle at the end of the statement.
  explicit Reader(const nlohmann::json&& value, std::string pointer = "") = delete;

  const nlohmann::json& value() const { return *value_; }
  const std::string& pointer() const { return pointer_; }
  [[noreturn]] void fail(const std::string& problem) const;

  // Objects.
  void expect_object() const;
  bool has(std::string_view key) const;  // present and not null
  Reader field(std::string_view key) const;  // required: absent or null fails
  std::optional<Reader> optional(std::string_view key) const;
  // Refuses members the caller does not know, so a misspelt optional field is
  // an error rather than silently ignored.
  void allow_only(std::initializer_list<std::string_view> known) const {
    allow_only(std::vector<std::string_view>(known));
  }
  void allow_only(const std::vector<std::string_view>& known) const;
  std::vector<std::pair<std::string, Reader>> members() const;

  // Arrays.
  size_t size() const;  // requires an array
  Reader at(size_t index) const;
  std::vector<Reader> items() const;

  // Scalars.
  std::string string() const;
  std::string nonempty_string() const;
  bool boolean() const;
  double number() const;  // finite
  double number_in(double min, double max) const;
  double positive_number() const;
  // An integer literal in [min, max]; never narrowed or wrapped.
  long long integer(long long min = std::numeric_limits<long long>::min(),
                    long long max = std::numeric_limits<long long>::max()) const;
  std::vector<std::string> nonempty_strings() const;  // array of non-empty strings
  // The member `key` as nonempty_strings(); absent or null is an empty list.
  std::vector<std::string> optional_nonempty_strings(std::string_view key) const;

  std::string type_name() const;

 private:
  const nlohmann::json* value_;
  std::string pointer_;
};

}  // namespace graft::json_input
