#include "gmap/json_reader.h"

#include <cmath>
#include <vector>

namespace faisceau {
namespace {

using json = nlohmann::json;

// Deeper documents are refused: no scene or map needs more than a handful.
constexpr int kMaxDepth = 64;

std::string line_and_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

// nlohmann's message without its "[json.exception...] parse error at line
// L, column C: " prefix (we say where ourselves).
std::string short_message(const std::string& what) {
  std::string s = what;
  const auto bracket = s.find("] ");
  if (bracket != std::string::npos) s = s.substr(bracket + 2);
  const auto column = s.find("column ");
  if (column != std::string::npos) {
    const auto colon = s.find(": ", column);
    if (colon != std::string::npos) s = s.substr(colon + 2);
  }
  return s;
}

// SAX handler: builds the DOM, bounds the depth, reports duplicate keys and
// errors with their byte position (nlohmann's DOM parser loses it for
// number overflow such as 1e999), and streams what JsonStreaming asks for.
class Handler {
 public:
  Handler(json& root, const std::string& text, const std::string& display,
          const WarningSink& warn, const JsonStreaming& streaming)
      : root_(root), dom_(root, true), text_(text), display_(display), warn_(warn), streaming_(streaming) {}

  bool null() { return done(dom_.null()); }
  bool boolean(bool v) { return done(dom_.boolean(v)); }
  bool number_integer(json::number_integer_t v) { return done(dom_.number_integer(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return done(dom_.number_unsigned(v)); }
  bool number_float(json::number_float_t v, const std::string& s) { return done(dom_.number_float(v, s)); }
  bool string(std::string& v) { return done(dom_.string(v)); }
  bool binary(json::binary_t& v) { return done(dom_.binary(v)); }
  bool start_object(std::size_t n) {
    enter();
    keys_.emplace_back();
    return dom_.start_object(n);
  }
  bool key(std::string& k) {
    if (!keys_.back().insert(k).second && warn_)
      warn_(display_, "duplicate key \"" + k + "\" (the last one is used)");
    if (depth_ == 1) {
      member_ = k;
      const auto it = streaming_.streamed.find(k);
      stream_ = it == streaming_.streamed.end() ? nullptr : &it->second;
      streamed_ = 0;  // a repeated member replaces the first
    }
    if (depth_ == 2 && member_ == streaming_.ordered_member && streaming_.member_order)
      streaming_.member_order->push_back(k);
    return dom_.key(k);
  }
  bool end_object() {
    --depth_;
    keys_.pop_back();
    return done(dom_.end_object());
  }
  bool start_array(std::size_t n) {
    enter();
    return dom_.start_array(n);
  }
  bool end_array() {
    --depth_;
    return done(dom_.end_array());
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) {
    // position counts characters read, the offending one included.
    throw InputError(display_ + ":" + line_and_column(text_, position ? position - 1 : 0),
                     short_message(ex.what()));
  }

 private:
  void enter() {
    if (++depth_ > kMaxDepth)
      throw InputError(display_, "JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
  }
  // After a value or a container ends: a complete element of the streamed
  // array goes to its reader and leaves the DOM.
  bool done(bool ok) {
    if (depth_ == 2 && stream_) {
      json& array = root_[member_];
      if (array.is_array() && !array.empty()) {
        (*stream_)(streamed_++, array.back());
        array.erase(array.size() - 1);
      }
    }
    return ok;
  }

  json& root_;
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  const std::string& text_;
  const std::string& display_;
  const WarningSink& warn_;
  const JsonStreaming& streaming_;
  int depth_ = 0;
  std::vector<std::set<std::string>> keys_;
  std::string member_;  // the root member being read
  const std::function<void(std::size_t, const json&)>* stream_ = nullptr;  // its element reader, if streamed
  std::size_t streamed_ = 0;
};

std::string type_name(const json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  if (v.is_boolean()) return "a boolean";
  return "null";
}

// RFC 6901 escaping of a key inside a pointer.
std::string escape_key(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

}  // namespace

json parse_json(const std::string& text, const std::string& display, const WarningSink& warn,
                const JsonStreaming& streaming) {
  json root;
  Handler handler(root, text, display, warn, streaming);
  json::sax_parse(text, &handler);
  return root;
}

JsonNode JsonNode::operator[](const char* key) const {
  expect_object();
  const auto it = value_->find(key);
  if (it == value_->end()) fail(std::string("missing field \"") + key + "\"");
  return JsonNode(*it, display_, pointer_ + "/" + escape_key(key));
}

JsonNode JsonNode::at(std::size_t index) const {
  return JsonNode((*value_)[index], display_, pointer_ + "/" + std::to_string(index));
}

const JsonNode& JsonNode::expect_object() const {
  if (!value_->is_object()) fail("expected an object, got " + type_name(*value_));
  return *this;
}

const JsonNode& JsonNode::expect_array() const {
  if (!value_->is_array()) fail("expected an array, got " + type_name(*value_));
  return *this;
}

void JsonNode::warn_unknown(const std::set<std::string>& known, const WarningSink& warn) const {
  if (!warn || !value_->is_object()) return;
  for (auto it = value_->begin(); it != value_->end(); ++it)
    if (!known.count(it.key()))
      warn(pointer_.empty() ? display_ + "#/" + escape_key(it.key())
                            : where() + "/" + escape_key(it.key()),
           "unknown field \"" + it.key() + "\" ignored" + did_you_mean(it.key(), known));
}

double JsonNode::number() const {
  if (!value_->is_number()) fail("expected a number, got " + type_name(*value_));
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail("number out of range");
  return x;
}

double JsonNode::number(const char* key, double fallback) const {
  return has(key) ? (*this)[key].number() : fallback;
}

long JsonNode::integer() const {
  const double x = number();
  if (x != std::floor(x) || std::fabs(x) > 1e15) fail("expected an integer");
  return static_cast<long>(x);
}

std::string JsonNode::string() const {
  if (!value_->is_string()) fail("expected a string, got " + type_name(*value_));
  return value_->get<std::string>();
}

std::string JsonNode::string(const char* key, const std::string& fallback) const {
  return has(key) ? (*this)[key].string() : fallback;
}

bool JsonNode::boolean(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const JsonNode n = (*this)[key];
  if (!n.value().is_boolean()) n.fail("expected true or false, got " + type_name(n.value()));
  return n.value().get<bool>();
}

glm::dvec3 JsonNode::vec3() const {
  if (!value_->is_array() || value_->size() != 3)
    fail("expected [x, y, z], got " + (value_->is_array() ? "an array of " + std::to_string(value_->size())
                                                          : type_name(*value_)));
  return {at(0).number(), at(1).number(), at(2).number()};
}

}  // namespace faisceau
