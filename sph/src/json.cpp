#include "slidechain_sph/json.hpp"

#include <cctype>
#include <cstdlib>

namespace slidechain::sph {

class JsonParser {
 public:
  explicit JsonParser(const std::string& t) : t_(t) {}

  Json parse_document() {
    Json v = value();
    ws();
    if (i_ != t_.size()) fail("trailing characters");
    return v;
  }

 private:
  const std::string& t_;
  size_t i_ = 0;

  [[noreturn]] void fail(const std::string& what) const {
    size_t line = 1;
    for (size_t k = 0; k < i_ && k < t_.size(); ++k)
      if (t_[k] == '\n') ++line;
    throw std::runtime_error("JSON parse error at line " + std::to_string(line) + ": " + what);
  }
  void ws() {
    while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
  }
  char peek() {
    ws();
    if (i_ >= t_.size()) fail("unexpected end of input");
    return t_[i_];
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++i_;
  }
  Json value() {
    char c = peek();
    Json v;
    if (c == '{') {
      v.type_ = Json::Type::Object;
      ++i_;
      if (peek() == '}') { ++i_; return v; }
      for (;;) {
        if (peek() != '"') fail("expected a string key");
        std::string k = string_literal();
        expect(':');
        v.obj_[k] = value();
        char d = peek();
        ++i_;
        if (d == '}') break;
        if (d != ',') fail("expected ',' or '}'");
      }
    } else if (c == '[') {
      v.type_ = Json::Type::Array;
      ++i_;
      if (peek() == ']') { ++i_; return v; }
      for (;;) {
        v.arr_.push_back(value());
        char d = peek();
        ++i_;
        if (d == ']') break;
        if (d != ',') fail("expected ',' or ']'");
      }
    } else if (c == '"') {
      v.type_ = Json::Type::String;
      v.s_ = string_literal();
    } else if (t_.compare(i_, 4, "true") == 0) {
      v.type_ = Json::Type::Bool; v.b_ = true; i_ += 4;
    } else if (t_.compare(i_, 5, "false") == 0) {
      v.type_ = Json::Type::Bool; v.b_ = false; i_ += 5;
    } else if (t_.compare(i_, 4, "null") == 0) {
      i_ += 4;
    } else {
      const char* begin = t_.c_str() + i_;
      char* end = nullptr;
      double d = std::strtod(begin, &end);
      if (end == begin) fail("unexpected character");
      v.type_ = Json::Type::Number;
      v.num_ = d;
      i_ += static_cast<size_t>(end - begin);
    }
    return v;
  }
  std::string string_literal() {
    expect('"');
    std::string out;
    while (i_ < t_.size() && t_[i_] != '"') {
      char c = t_[i_++];
      if (c == '\\') {
        if (i_ >= t_.size()) fail("bad escape");
        char e = t_[i_++];
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': i_ += 4; out += '?'; break;  // non-ASCII escapes are not needed in case files
          default: out += e;
        }
      } else {
        out += c;
      }
    }
    if (i_ >= t_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
};

Json Json::parse(const std::string& text) { return JsonParser(text).parse_document(); }

}  // namespace slidechain::sph
