// Minimal JSON reader for slidechain-sph case files (objects, arrays, numbers, strings,
// booleans, null). Written for this project: the case file is small and read once.
#pragma once
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace slidechain::sph {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };

  Json() = default;
  static Json parse(const std::string& text);

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::Null; }
  bool is_number() const { return type_ == Type::Number; }
  bool is_string() const { return type_ == Type::String; }
  bool is_bool() const { return type_ == Type::Bool; }
  bool is_array() const { return type_ == Type::Array; }
  bool is_object() const { return type_ == Type::Object; }

  double number() const { return num_; }
  bool boolean() const { return b_; }
  const std::string& str() const { return s_; }
  const std::vector<Json>& array() const { return arr_; }
  const std::map<std::string, Json>& object() const { return obj_; }

  bool has(const std::string& key) const { return is_object() && obj_.count(key) > 0; }
  const Json& at(const std::string& key) const { return obj_.at(key); }

 private:
  friend class JsonParser;
  Type type_ = Type::Null;
  double num_ = 0.0;
  bool b_ = false;
  std::string s_;
  std::vector<Json> arr_;
  std::map<std::string, Json> obj_;
};

}  // namespace slidechain::sph
