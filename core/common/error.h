// The one error type core modules throw: what went wrong, in the domain's
// words, with named details a client can act on. Only the server knows what
// each kind means in HTTP (its status, the error body's type):
// server/error_mapping.cpp; the details are written as a JSON object by the
// wire layer (wire::to_json).
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace graft {

enum class ErrorKind {
  BadArgument,          // a field, parameter or argument is missing, malformed or out of range
  Unauthenticated,      // no inbound API key, or a wrong one
  NotPermitted,         // the key is valid but may not do this (e.g. scene writes)
  NotFound,             // no such scene, object, class, frame, tool or route
  Conflict,             // the target's state forbids it (e.g. a file-owned scene)
  VersionMismatch,      // If-Match names another version than the current one
  TooLarge,             // a body, upload or archive beyond its configured limit
  UnsupportedEncoding,  // a content type or content coding the server does not read
  Unparseable,          // a question no question form matches, or lacking a part its module needs
  HeadersTooLarge,      // request header fields beyond their limit
  RateLimited,          // every place is taken (the model gate, the connection caps); details retry_after_s
  Internal,             // a fault of the server itself
  DiskFull,             // the data directory's disk is full
  Upstream,             // the model server failed or replied with something unusable
  UpstreamTimeout,      // the model server did not reply in time
  Unavailable,          // the server cannot serve now (starting, shutting down); details retry_after_s
  StoreUnavailable,     // the shared scene store is unreachable; details retry_after_s
};

class Details;

// A value that is already JSON text (a model's tool-call arguments, which the
// model client checked parse): written as that value, not as a string.
struct JsonText {
  std::string text;
};

// One detail's value: text, a whole or real number, a flag, a list of texts
// or of whole numbers, JSON text, or details of its own.
class DetailValue {
 public:
  using Strings = std::vector<std::string>;
  using Wholes = std::vector<std::int64_t>;
  using Nested = std::shared_ptr<const Details>;
  using Storage =
      std::variant<std::string, std::int64_t, std::uint64_t, double, bool, Strings, Wholes, JsonText, Nested>;

  DetailValue(const char* text) : value_(std::string(text)) {}
  DetailValue(std::string text) : value_(std::move(text)) {}
  DetailValue(bool flag) : value_(flag) {}
  DetailValue(std::nullptr_t) = delete;  // no null details: leave the name out
  template <typename Whole, std::enable_if_t<std::is_integral_v<Whole> && !std::is_same_v<Whole, bool>, int> = 0>
  DetailValue(Whole number) {
    if constexpr (std::is_signed_v<Whole>)
      value_ = static_cast<std::int64_t>(number);
    else
      value_ = static_cast<std::uint64_t>(number);
  }
  DetailValue(double number) : value_(number) {}
  DetailValue(Strings texts) : value_(std::move(texts)) {}
  template <typename Whole, std::enable_if_t<std::is_integral_v<Whole> && std::is_signed_v<Whole>, int> = 0>
  DetailValue(const std::vector<Whole>& numbers) : value_(Wholes(numbers.begin(), numbers.end())) {}
  DetailValue(JsonText json) : value_(std::move(json)) {}
  DetailValue(Details nested);

  const Storage& storage() const { return value_; }
  // The text, or null when the value is not text.
  const std::string* text() const { return std::get_if<std::string>(&value_); }

 private:
  Storage value_;
};

// Named values, each name once: what a client needs to correct its request
// (the field at fault, the classes a scene has, when to retry).
class Details {
 public:
  struct Entry {
    std::string name;
    DetailValue value;
  };

  Details() = default;
  Details(std::initializer_list<Entry> entries) {
    for (const Entry& entry : entries) set(entry.name, entry.value);
  }

  // Adds `name`, or replaces its value.
  void set(std::string name, DetailValue value) {
    for (Entry& entry : entries_) {
      if (entry.name == name) {
        entry.value = std::move(value);
        return;
      }
    }
    entries_.push_back({std::move(name), std::move(value)});
  }
  // The value named `name`, or null.
  const DetailValue* find(std::string_view name) const {
    for (const Entry& entry : entries_)
      if (entry.name == name) return &entry.value;
    return nullptr;
  }
  bool empty() const { return entries_.empty(); }
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

inline DetailValue::DetailValue(Details nested) : value_(std::make_shared<const Details>(std::move(nested))) {}

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message, Details details = {})
      : std::runtime_error(message), kind_(kind), message_(message), details_(std::move(details)) {}
  ErrorKind kind() const { return kind_; }
  // The whole message: what() stops at the first NUL, and messages quote client text.
  const std::string& message() const { return message_; }
  // Structured extras, e.g. the scene's classes for an unknown class; empty for none.
  const Details& details() const { return details_; }

 private:
  ErrorKind kind_;
  std::string message_;
  Details details_;
};

}  // namespace graft
