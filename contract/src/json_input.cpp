#include "gransweep/json_input.hpp"

#include <algorithm>
#include <unordered_set>
#include <vector>

#include "gransweep/errors.hpp"
#include "gransweep/json_schema.hpp"
#include "gransweep/message_text.hpp"

namespace gransweep {
namespace {

using Json = nlohmann::json;

// "~" and "/" escaped as a JSON pointer's reference token writes them.
std::string pointer_token(const std::string& key) {
  return json_pointer({key}).substr(1);
}

// One open array or object, and where it sits in its parent.
struct Frame {
  bool array = false;
  std::string token;                          // its reference token in the parent
  std::size_t next_index = 0;                 // array: the index of the next element
  std::string key;                            // object: the key whose value comes next
  std::vector<std::string> keys;              // object: its keys, while few
  std::unordered_set<std::string> many_keys;  // object: its keys, once many
  bool seen(const std::string& k) {
    constexpr std::size_t kLinear = 16;  // most objects have a few keys: no hashing
    if (many_keys.empty()) {
      if (std::find(keys.begin(), keys.end(), k) != keys.end()) return true;
      keys.push_back(k);
      if (keys.size() > kLinear) {
        many_keys.insert(keys.begin(), keys.end());
        keys.clear();
      }
      return false;
    }
    return !many_keys.insert(k).second;
  }
};

// nlohmann's DOM builder behind the checks. Not the parse callback: its parser rescans
// the whole parent after every object (quadratic: 20 s instead of 0.5 s for a scene of
// 200,000 particles).
class StrictSax {
 public:
  StrictSax(Json& result, const std::string& at) : dom_(result), at_(at) {}

  bool null() { return value() && dom_.null(); }
  bool boolean(bool v) { return value() && dom_.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return value() && dom_.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& s) {
    return value() && dom_.number_float(v, s);
  }
  bool string(Json::string_t& v) {
    const std::string token = child_token();
    if (v.find('\0') != std::string::npos) {
      refuse(pointer() + (stack_.empty() ? "" : "/" + token),
             "a string holding a NUL character (\\u0000)");
    }
    return dom_.string(v);
  }
  bool binary(Json::binary_t& v) { return value() && dom_.binary(v); }
  bool start_object(std::size_t n) { return open(false) && dom_.start_object(n); }
  bool start_array(std::size_t n) { return open(true) && dom_.start_array(n); }
  bool end_object() {
    stack_.pop_back();
    return dom_.end_object();
  }
  bool end_array() {
    stack_.pop_back();
    return dom_.end_array();
  }
  bool key(Json::string_t& k) {
    Frame& top = stack_.back();
    top.key = k;
    if (k.find('\0') != std::string::npos) {
      refuse(pointer() + "/" + pointer_token(k), "a key holding a NUL character (\\u0000)");
    }
    if (top.seen(k)) {
      refuse(pointer() + "/" + pointer_token(k),
             "the key \"" + k + "\" appears twice in one object (keys must differ)");
    }
    return dom_.key(k);
  }
  // A template, as the parser calls it: the exception keeps its type (parse_error,
  // out_of_range) when the DOM builder throws it, as Json::parse does.
  template <class Exception>
  bool parse_error(std::size_t position, const std::string& token, const Exception& e) {
    return dom_.parse_error(position, token, e);
  }

 private:
  bool value() {
    child_token();
    return true;
  }

  bool open(bool array) {
    Frame f;
    f.array = array;
    f.token = child_token();
    stack_.push_back(std::move(f));
    if (stack_.size() > static_cast<std::size_t>(kMaxJsonDepth)) {
      refuse(pointer(), "nested deeper than " + std::to_string(kMaxJsonDepth) +
                            " arrays and objects (the limit for every input)");
    }
    return true;
  }

  // The reference token of the value that starts now, inside the open container.
  std::string child_token() {
    if (stack_.empty()) return {};
    Frame& top = stack_.back();
    return top.array ? std::to_string(top.next_index++) : pointer_token(top.key);
  }

  // The pointer of the innermost open container.
  std::string pointer() const {
    std::string out;
    for (std::size_t i = 1; i < stack_.size(); ++i) out += "/" + stack_[i].token;
    return out;
  }

  [[noreturn]] void refuse(const std::string& pointer, const std::string& problem) const {
    const std::string where = pointer.empty() ? "/" : pointer;
    throw InvalidInput({at_ + echoed(where) + ": " + echoed(problem)});
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::string at_;
  std::vector<Frame> stack_;
};

}  // namespace

Json parse_json_input(const std::string& text, const std::string& at) {
  Json result;
  StrictSax sax(result, at);
  Json::sax_parse(text, &sax);
  return result;
}

}  // namespace gransweep
