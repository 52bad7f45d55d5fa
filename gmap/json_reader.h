// Strict reading of JSON documents: parse errors name the line and column,
// nesting is bounded (no stack overflow on hostile input), numbers are
// finite, and typed access names the JSON pointer of what is wrong.
// Shared by the scene loader and the map reader.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "gmap/diagnostics.h"

namespace faisceau {

// What a reader of a large document asks of the parser, so that the bulk of
// the document never exists as one DOM (a map of 10^6 regions would take
// gigabytes): each element of a root member's array named in `streamed` is
// handed to its function as soon as it is complete, then dropped from the
// DOM; the order of the members of the root's object `ordered_member` is
// recorded (the DOM sorts keys).
struct JsonStreaming {
  std::map<std::string, std::function<void(std::size_t index, const nlohmann::json& element)>> streamed;
  std::string ordered_member;
  std::vector<std::string>* member_order = nullptr;
};

// Parses `text`; `display` names the document in errors ("file:line:col").
// Duplicate keys keep the last value and warn.
nlohmann::json parse_json(const std::string& text, const std::string& display,
                          const WarningSink& warn, const JsonStreaming& streaming = {});

// A JSON value with its place in the document, for error messages.
class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string display, std::string pointer = "")
      : value_(&value), display_(std::move(display)), pointer_(std::move(pointer)) {}

  const nlohmann::json& value() const { return *value_; }
  std::string where() const { return pointer_.empty() ? display_ : display_ + "#" + pointer_; }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(where(), what); }

  bool has(const char* key) const { return value_->is_object() && value_->contains(key); }
  JsonNode operator[](const char* key) const;        // required member
  JsonNode at(std::size_t index) const;              // array element
  std::size_t size() const { return value_->size(); }

  const JsonNode& expect_object() const;
  const JsonNode& expect_array() const;
  // Warns about members not in `known`.
  void warn_unknown(const std::set<std::string>& known, const WarningSink& warn) const;

  double number() const;          // finite
  double number(const char* key, double fallback) const;
  long integer() const;           // an integral number
  std::string string() const;
  std::string string(const char* key, const std::string& fallback) const;
  bool boolean(const char* key, bool fallback) const;
  glm::dvec3 vec3() const;        // [x, y, z], finite

 private:
  const nlohmann::json* value_;
  std::string display_;
  std::string pointer_;
};

}  // namespace faisceau
