// Reads the fields of one JSON object strictly: each accessor checks type and finiteness,
// records a FieldError naming the full path on failure, and finish() rejects unknown keys.
// Range checks belong to the validators; this layer only turns JSON into typed values.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/enum_names.hpp"
#include "scene/field_error.hpp"

namespace granlab {

class JsonObjectReader {
 public:
  // `object` must outlive the reader. A non-object records an error and reads nothing.
  JsonObjectReader(const nlohmann::json& object, std::string path, std::vector<FieldError>& errors);

  void number(const char* key, double& out, const char* unit);
  void optional_number(const char* key, std::optional<double>& out, const char* unit);
  void integer(const char* key, int& out);
  void unsigned_integer(const char* key, std::uint64_t& out);
  void boolean(const char* key, bool& out);
  void string(const char* key, std::string& out);
  // A non-empty array of finite numbers.
  void number_list(const char* key, std::vector<double>& out, const char* unit);

  // A string naming one of E's values (its name table, enum_names.hpp).
  template <NamedEnum E>
  void choice(const char* key, E& out);

  // A nested object; errors inside it carry the nested path.
  JsonObjectReader object(const char* key);
  bool has(const char* key) const;

  // Records an error for every key that no accessor asked for.
  void finish();

  std::string path_of(const char* key) const;
  static std::string describe(const nlohmann::json& value);  // value as text, with its JSON type

 private:
  const nlohmann::json* find(const char* key);  // nullptr (and an error) when missing
  void fail(const char* key, const std::string& value, const std::string& allowed);
  bool choice_text(const char* key, std::string& out, const std::string& allowed);

  const nlohmann::json* object_;
  std::string path_;
  std::vector<FieldError>* errors_;
  std::set<std::string> seen_;
};

template <NamedEnum E>
void JsonObjectReader::choice(const char* key, E& out) {
  const std::string allowed = enum_choices<E>();
  std::string text;
  if (!choice_text(key, text, allowed)) return;
  if (const std::optional<E> value = enum_from_name<E>(text))
    out = *value;
  else
    fail(key, nlohmann::json(text).dump(), allowed);
}

}  // namespace granlab
