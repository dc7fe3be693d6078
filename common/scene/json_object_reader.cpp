#include "scene/json_object_reader.hpp"

#include <cmath>
#include <limits>

namespace granlab {

using nlohmann::json;

namespace {
const json& empty_object() {
  static const json e = json::object();
  return e;
}
}  // namespace

JsonObjectReader::JsonObjectReader(const json& object, std::string path,
                                   std::vector<FieldError>& errors)
    : object_(&object), path_(std::move(path)), errors_(&errors) {
  if (!object.is_object()) {
    errors.push_back({path_, describe(object), "a JSON object"});
    object_ = &empty_object();
  }
}

std::string JsonObjectReader::path_of(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

std::string JsonObjectReader::describe(const json& value) {
  if (value.is_null()) return "null";
  std::string text = value.dump();
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  if (value.is_string()) return text + " (a string)";
  if (value.is_boolean()) return text + " (a boolean)";
  if (value.is_object()) return text + " (an object)";
  if (value.is_array()) return text + " (an array)";
  return text;
}

void JsonObjectReader::fail(const char* key, const std::string& value, const std::string& allowed) {
  errors_->push_back({path_of(key), value, allowed});
}

bool JsonObjectReader::has(const char* key) const { return object_->contains(key); }

const json* JsonObjectReader::find(const char* key) {
  seen_.insert(key);
  auto it = object_->find(key);
  if (it == object_->end()) return nullptr;
  return &*it;
}

void JsonObjectReader::number(const char* key, double& out, const char* unit) {
  const json* v = find(key);
  const std::string allowed = std::string("a finite number (") + unit + ")";
  if (!v) return fail(key, "missing", allowed);
  if (!v->is_number()) return fail(key, describe(*v), allowed);
  const double x = v->get<double>();
  if (!std::isfinite(x)) return fail(key, describe(*v), allowed);
  out = x == 0.0 ? 0.0 : x;  // normalise -0 to 0
}

void JsonObjectReader::number_list(const char* key, std::vector<double>& out, const char* unit) {
  const json* v = find(key);
  const std::string allowed = std::string("a non-empty array of finite numbers (") + unit + ")";
  if (!v) return fail(key, "missing", allowed);
  if (!v->is_array() || v->empty()) return fail(key, describe(*v), allowed);
  std::vector<double> xs;
  for (const auto& e : *v) {
    if (!e.is_number() || !std::isfinite(e.get<double>())) return fail(key, describe(*v), allowed);
    xs.push_back(e.get<double>() == 0.0 ? 0.0 : e.get<double>());
  }
  out = std::move(xs);
}

void JsonObjectReader::optional_number(const char* key, std::optional<double>& out,
                                       const char* unit) {
  if (!has(key)) {
    seen_.insert(key);
    out.reset();
    return;
  }
  double x = 0.0;
  const std::size_t before = errors_->size();
  number(key, x, unit);
  if (errors_->size() == before) out = x;
}

void JsonObjectReader::integer(const char* key, int& out) {
  const json* v = find(key);
  const std::string allowed = "an integer";
  if (!v) return fail(key, "missing", allowed);
  if (v->is_number_integer()) {
    const auto x = v->get<std::int64_t>();
    if (v->is_number_unsigned() && v->get<std::uint64_t>() > std::uint64_t(INT32_MAX))
      return fail(key, describe(*v), "an integer below 2^31");
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      return fail(key, describe(*v), "an integer of magnitude below 2^31");
    out = static_cast<int>(x);
    return;
  }
  // 3.0 is accepted as 3: scripts often write integers through floating-point code.
  if (v->is_number_float()) {
    const double x = v->get<double>();
    if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 2147483647.0) {
      out = static_cast<int>(x);
      return;
    }
  }
  fail(key, describe(*v), allowed);
}

void JsonObjectReader::unsigned_integer(const char* key, std::uint64_t& out) {
  const json* v = find(key);
  const std::string allowed = "an integer from 0 to 2^64-1";
  if (!v) return fail(key, "missing", allowed);
  if (v->is_number_unsigned()) {
    out = v->get<std::uint64_t>();
    return;
  }
  if (v->is_number_integer() && v->get<std::int64_t>() >= 0) {
    out = static_cast<std::uint64_t>(v->get<std::int64_t>());
    return;
  }
  fail(key, describe(*v), allowed);
}

void JsonObjectReader::boolean(const char* key, bool& out) {
  const json* v = find(key);
  if (!v) return fail(key, "missing", "true or false");
  if (!v->is_boolean()) return fail(key, describe(*v), "true or false");
  out = v->get<bool>();
}

void JsonObjectReader::string(const char* key, std::string& out) {
  const json* v = find(key);
  if (!v) return fail(key, "missing", "a string");
  if (!v->is_string()) return fail(key, describe(*v), "a string");
  out = v->get<std::string>();
}

bool JsonObjectReader::choice_text(const char* key, std::string& out, const std::string& allowed) {
  const json* v = find(key);
  if (!v) {
    fail(key, "missing", allowed);
    return false;
  }
  if (!v->is_string()) {
    fail(key, describe(*v), allowed);
    return false;
  }
  out = v->get<std::string>();
  return true;
}

JsonObjectReader JsonObjectReader::object(const char* key) {
  const json* v = find(key);
  if (!v) {
    fail(key, "missing", "a JSON object");
    // The fields of a missing object are not reported again, one by one.
    static thread_local std::vector<FieldError> discarded;
    discarded.clear();
    static const json placeholder = json::object();
    return JsonObjectReader(placeholder, path_of(key), discarded);
  }
  return JsonObjectReader(*v, path_of(key), *errors_);
}

void JsonObjectReader::finish() {
  for (auto it = object_->begin(); it != object_->end(); ++it) {
    if (!seen_.count(it.key())) {
      std::string known;
      for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
      errors_->push_back({path_of(it.key().c_str()), describe(it.value()),
                          "no such field here (known: " + known + ")"});
    }
  }
}

}  // namespace granlab
