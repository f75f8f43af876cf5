// Private to the scene module: typed, validating access to a JSON document that
// reports failures with the file and the JSON pointer of the offending value.
#pragma once

#include <cmath>
#include <string>

#include "scene/scene.h"

namespace graft::scene::detail {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, std::string file, std::string path)
      : value_(value), file_(std::move(file)), path_(std::move(path)) {}

  const nlohmann::json& value() const { return value_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& problem) const {
    throw SceneFormatError(LoadFailure{file_, path_.empty() ? "/" : path_, problem});
  }

  bool has(const std::string& key) const { return value_.is_object() && value_.contains(key); }

  JsonReader field(const std::string& key) const {
    expect_object();
    if (!value_.contains(key)) {
      JsonReader(value_, file_, path_ + "/" + key).fail("missing required field '" + key + "'");
    }
    return JsonReader(value_.at(key), file_, path_ + "/" + key);
  }
  JsonReader at(size_t i) const {
    return JsonReader(value_.at(i), file_, path_ + "/" + std::to_string(i));
  }

  void expect_object() const {
    if (!value_.is_object()) fail("expected an object, got " + type_name());
  }
  size_t array_size() const {
    if (!value_.is_array()) fail("expected an array, got " + type_name());
    return value_.size();
  }

  std::string string() const {
    if (!value_.is_string()) fail("expected a string, got " + type_name());
    return value_.get<std::string>();
  }
  std::string nonempty_string() const {
    std::string s = string();
    if (s.empty()) fail("must not be empty");
    return s;
  }
  double number() const {
    if (!value_.is_number()) fail("expected a number, got " + type_name());
    const double x = value_.get<double>();
    if (!std::isfinite(x)) fail("must be finite");
    return x;
  }
  // JSON has no NaN literal; nlohmann reads "NaN"-like values only as strings or
  // nulls, which number() already rejects. Overflowing literals become inf.
  double positive_number() const {
    const double x = number();
    if (!(x > 0)) fail("must be positive, got " + std::to_string(x));
    return x;
  }
  int integer() const {
    if (!value_.is_number_integer()) fail("expected an integer, got " + type_name());
    return value_.get<int>();
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vector() const {
    if (array_size() != N) fail("expected " + std::to_string(N) + " numbers, got " +
                                std::to_string(value_.size()));
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = at(i).number();
    return v;
  }

 private:
  std::string type_name() const { return value_.is_null() ? "null" : value_.type_name(); }

  const nlohmann::json& value_;
  std::string file_;
  std::string path_;
};

// Unit quaternion (w, x, y, z); small drift is normalised, anything else fails.
Eigen::Quaterniond read_unit_quaternion(const JsonReader& reader);
// A unit vector; small drift is normalised, zero or far-from-unit fails.
Vec3 read_unit_vector(const JsonReader& reader);

}  // namespace graft::scene::detail
