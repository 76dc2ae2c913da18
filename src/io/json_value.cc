#include "io/json_value.h"

#include "io/json_writer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "io/number_format.h"

namespace posebudget {

JsonValue::JsonValue(bool b) : type_(Type::kBoolean), boolean_(b) {}
JsonValue::JsonValue(int n) : type_(Type::kNumber), text_(std::to_string(n)) {}
JsonValue::JsonValue(std::int64_t n) : type_(Type::kNumber), text_(std::to_string(n)) {}
JsonValue::JsonValue(double x) : type_(Type::kNumber) {
  if (!std::isfinite(x)) throw std::invalid_argument("JSON has no NaN or infinity");
  text_ = FormatNumber(x);
}
JsonValue::JsonValue(const char* s) : type_(Type::kString), text_(s) {}
JsonValue::JsonValue(std::string s) : type_(Type::kString), text_(std::move(s)) {}

JsonValue JsonValue::NumberText(const std::string& json_number) {
  JsonValue v;
  v.type_ = Type::kNumber;
  v.text_ = json_number;
  return v;
}

JsonValue JsonValue::MakeArray() {
  JsonValue v;
  v.type_ = Type::kArray;
  return v;
}

JsonValue JsonValue::MakeObject() {
  JsonValue v;
  v.type_ = Type::kObject;
  return v;
}

namespace {
[[noreturn]] void Mismatch(const char* wanted) {
  throw std::runtime_error(std::string("JSON value is not ") + wanted);
}
}  // namespace

bool JsonValue::boolean() const {
  if (type_ != Type::kBoolean) Mismatch("a boolean");
  return boolean_;
}

double JsonValue::number() const {
  if (type_ != Type::kNumber) Mismatch("a number");
  return std::strtod(text_.c_str(), nullptr);
}

const std::string& JsonValue::number_text() const {
  if (type_ != Type::kNumber) Mismatch("a number");
  return text_;
}

const std::string& JsonValue::string() const {
  if (type_ != Type::kString) Mismatch("a string");
  return text_;
}

const std::vector<JsonValue>& JsonValue::items() const {
  if (type_ != Type::kArray && type_ != Type::kObject) Mismatch("an array or an object");
  return items_;
}

const std::vector<std::string>& JsonValue::keys() const {
  if (type_ != Type::kObject) Mismatch("an object");
  return keys_;
}

const JsonValue* JsonValue::Find(const std::string& key) const {
  if (type_ != Type::kObject) return nullptr;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) return &items_[i];
  }
  return nullptr;
}

const JsonValue* JsonValue::FindPath(const std::string& dotted) const {
  const JsonValue* v = this;
  std::size_t start = 0;
  while (v) {
    const std::size_t dot = dotted.find('.', start);
    v = v->Find(dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return v;
    start = dot + 1;
  }
  return nullptr;
}

JsonValue& JsonValue::Set(const std::string& key, JsonValue value) {
  if (type_ != Type::kObject) Mismatch("an object");
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) {
      items_[i] = std::move(value);
      return *this;
    }
  }
  keys_.push_back(key);
  items_.push_back(std::move(value));
  return *this;
}

JsonValue& JsonValue::Push(JsonValue value) {
  if (type_ != Type::kArray) Mismatch("an array");
  items_.push_back(std::move(value));
  return *this;
}

std::string JsonQuote(const std::string& text) {
  // JsonWriter's quoting (escapes, valid UTF-8), then the three characters
  // that could close or open markup where the JSON sits inside a <script>.
  const std::string quoted = JsonWriter::Quote(text);
  std::string out;
  out.reserve(quoted.size());
  for (const char c : quoted) {
    switch (c) {
      case '<':
        out += "\\u003c";
        break;
      case '>':
        out += "\\u003e";
        break;
      case '&':
        out += "\\u0026";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void JsonValue::SerializeTo(std::string& out) const {
  switch (type_) {
    case Type::kNull:
      out += "null";
      return;
    case Type::kBoolean:
      out += boolean_ ? "true" : "false";
      return;
    case Type::kNumber:
      out += text_;
      return;
    case Type::kString:
      out += JsonQuote(text_);
      return;
    case Type::kArray:
    case Type::kObject: {
      const bool object = type_ == Type::kObject;
      out += object ? '{' : '[';
      for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i > 0) out += ',';
        if (object) out += JsonQuote(keys_[i]) + ":";
        items_[i].SerializeTo(out);
      }
      out += object ? '}' : ']';
      return;
    }
  }
}

std::string JsonValue::Serialize() const {
  std::string out;
  SerializeTo(out);
  return out;
}

namespace {

// Recursive descent over the RFC 8259 grammar; depth-limited so a hostile
// file cannot overflow the stack.
class Parser {
 public:
  Parser(const std::string& text, const std::string& file) : text_(text), file_(file) {}

  JsonValue ParseDocument() {
    SkipSpace();
    JsonValue v = ParseValue(0);
    SkipSpace();
    if (pos_ != text_.size()) Fail("unexpected text after the JSON value");
    return v;
  }

 private:
  static constexpr int kMaxDepth = 200;

  [[noreturn]] void Fail(const std::string& message) const {
    int line = 1, column = 1;
    for (std::size_t i = 0; i < pos_ && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw JsonError(file_, line, column, message);
  }

  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }

  void SkipSpace() {
    while (!AtEnd() && (Peek() == ' ' || Peek() == '\t' || Peek() == '\n' || Peek() == '\r')) {
      ++pos_;
    }
  }

  void Expect(const char* literal) {
    for (const char* c = literal; *c; ++c) {
      if (Peek() != *c) Fail(std::string("expected '") + literal + "'");
      ++pos_;
    }
  }

  JsonValue ParseValue(int depth) {
    if (depth > kMaxDepth) Fail("nesting too deep");
    if (AtEnd()) Fail("unexpected end of the file (truncated?)");
    const char c = Peek();
    if (c == '{') return ParseObject(depth);
    if (c == '[') return ParseArray(depth);
    if (c == '"') return JsonValue(ParseString());
    if (c == 't') {
      Expect("true");
      return JsonValue(true);
    }
    if (c == 'f') {
      Expect("false");
      return JsonValue(false);
    }
    if (c == 'n') {
      Expect("null");
      return JsonValue();
    }
    if (c == '-' || (c >= '0' && c <= '9')) return ParseNumber();
    Fail(std::string("unexpected character '") + c + "'");
  }

  JsonValue ParseObject(int depth) {
    ++pos_;  // {
    JsonValue v = JsonValue::MakeObject();
    SkipSpace();
    if (Peek() == '}') {
      ++pos_;
      return v;
    }
    while (true) {
      SkipSpace();
      if (Peek() != '"') Fail("expected a string key");
      const std::size_t key_pos = pos_;
      std::string key = ParseString();
      if (v.Find(key)) {
        pos_ = key_pos;
        Fail("duplicate key '" + key + "'");
      }
      SkipSpace();
      if (Peek() != ':') Fail("expected ':'");
      ++pos_;
      SkipSpace();
      v.Set(key, ParseValue(depth + 1));
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      if (Peek() == '}') {
        ++pos_;
        return v;
      }
      Fail(AtEnd() ? "unexpected end of the file (truncated?)" : "expected ',' or '}'");
    }
  }

  JsonValue ParseArray(int depth) {
    ++pos_;  // [
    JsonValue v = JsonValue::MakeArray();
    SkipSpace();
    if (Peek() == ']') {
      ++pos_;
      return v;
    }
    while (true) {
      SkipSpace();
      v.Push(ParseValue(depth + 1));
      SkipSpace();
      if (Peek() == ',') {
        ++pos_;
        continue;
      }
      if (Peek() == ']') {
        ++pos_;
        return v;
      }
      Fail(AtEnd() ? "unexpected end of the file (truncated?)" : "expected ',' or ']'");
    }
  }

  unsigned ParseHex4() {
    unsigned code = 0;
    for (int i = 0; i < 4; ++i) {
      const char h = Peek();
      unsigned d;
      if (h >= '0' && h <= '9') {
        d = static_cast<unsigned>(h - '0');
      } else if (h >= 'a' && h <= 'f') {
        d = static_cast<unsigned>(h - 'a' + 10);
      } else if (h >= 'A' && h <= 'F') {
        d = static_cast<unsigned>(h - 'A' + 10);
      } else {
        Fail("expected 4 hex digits after \\u");
      }
      code = code * 16 + d;
      ++pos_;
    }
    return code;
  }

  static void AppendUtf8(std::string& out, unsigned code) {
    if (code < 0x80) {
      out += static_cast<char>(code);
    } else if (code < 0x800) {
      out += static_cast<char>(0xC0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xE0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  std::string ParseString() {
    ++pos_;  // opening quote
    std::string out;
    while (true) {
      if (AtEnd()) Fail("unterminated string (truncated?)");
      const char c = text_[pos_];
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) Fail("control character in a string");
      if (c != '\\') {
        out += c;
        ++pos_;
        continue;
      }
      ++pos_;
      const char e = Peek();
      ++pos_;
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned code = ParseHex4();
          if (code >= 0xD800 && code < 0xDC00) {
            if (Peek() != '\\') Fail("lone high surrogate");
            ++pos_;
            if (Peek() != 'u') Fail("lone high surrogate");
            ++pos_;
            const unsigned low = ParseHex4();
            if (low < 0xDC00 || low >= 0xE000) Fail("invalid low surrogate");
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
          } else if (code >= 0xDC00 && code < 0xE000) {
            Fail("lone low surrogate");
          }
          AppendUtf8(out, code);
          break;
        }
        default:
          --pos_;
          Fail("invalid escape in a string");
      }
    }
  }

  JsonValue ParseNumber() {
    const std::size_t start = pos_;
    auto digits = [&] {
      const std::size_t from = pos_;
      while (!AtEnd() && Peek() >= '0' && Peek() <= '9') ++pos_;
      return pos_ - from;
    };
    if (Peek() == '-') ++pos_;
    if (Peek() == '0') {
      ++pos_;
    } else if (digits() == 0) {
      Fail("expected a digit");
    }
    if (Peek() == '.') {
      ++pos_;
      if (digits() == 0) Fail("expected a digit after '.'");
    }
    if (Peek() == 'e' || Peek() == 'E') {
      ++pos_;
      if (Peek() == '+' || Peek() == '-') ++pos_;
      if (digits() == 0) Fail("expected a digit in the exponent");
    }
    const std::string text = text_.substr(start, pos_ - start);
    if (!std::isfinite(std::strtod(text.c_str(), nullptr))) {
      pos_ = start;
      Fail("number out of range");
    }
    return JsonValue::NumberText(text);
  }

  const std::string& text_;
  const std::string& file_;
  std::size_t pos_ = 0;
};

}  // namespace

JsonValue ParseJson(const std::string& text, const std::string& file) {
  return Parser(text, file).ParseDocument();
}

}  // namespace posebudget
