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

class StrictChecks {
 public:
  explicit StrictChecks(const std::string& at) : at_(at) {}

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start: {
        Frame f;
        f.array = event == Json::parse_event_t::array_start;
        f.token = child_token();
        stack_.push_back(std::move(f));
        if (stack_.size() > static_cast<std::size_t>(kMaxJsonDepth)) {
          refuse(pointer(), "nested deeper than " + std::to_string(kMaxJsonDepth) +
                                " arrays and objects (the limit for every input)");
        }
        break;
      }
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        stack_.pop_back();
        break;
      case Json::parse_event_t::key: {
        Frame& top = stack_.back();
        top.key = parsed.get_ref<const std::string&>();
        if (top.key.find('\0') != std::string::npos) {
          refuse(pointer() + "/" + pointer_token(top.key),
                 "a key holding a NUL character (\\u0000)");
        }
        if (top.seen(top.key)) {
          refuse(pointer() + "/" + pointer_token(top.key),
                 "the key \"" + top.key + "\" appears twice in one object (keys must differ)");
        }
        break;
      }
      case Json::parse_event_t::value: {
        const std::string token = child_token();
        if (parsed.is_string() &&
            parsed.get_ref<const std::string&>().find('\0') != std::string::npos) {
          refuse(pointer() + (stack_.empty() ? "" : "/" + token),
                 "a string holding a NUL character (\\u0000)");
        }
        break;
      }
    }
    return true;
  }

 private:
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

  std::string at_;
  std::vector<Frame> stack_;
};

}  // namespace

Json parse_json_input(const std::string& text, const std::string& at) {
  return Json::parse(text, StrictChecks(at));
}

}  // namespace gransweep
