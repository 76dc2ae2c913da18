// A strict JSON (RFC 8259) checker for the manifests the tool writes: one
// value, whitespace only around it; numbers in JSON's grammar only (no 0123,
// +1, 1., .5, nan, inf); strings of valid UTF-8 with no raw control
// characters and only the escapes the RFC allows; no duplicate keys in an
// object. Header-only.
#pragma once

#include <cstddef>
#include <set>
#include <string>

namespace posebudget::testing {

class StrictJsonChecker {
 public:
  // True when `text` is valid; otherwise false and `error()` says where.
  bool Check(const std::string& text) {
    text_ = &text;
    i_ = 0;
    error_.clear();
    SkipSpace();
    if (!Value(0)) return false;
    SkipSpace();
    if (i_ != text.size()) return Fail("text after the value");
    return true;
  }
  const std::string& error() const { return error_; }

 private:
  bool Fail(const std::string& what) {
    if (error_.empty()) {
      const std::size_t from = i_ > 20 ? i_ - 20 : 0;
      error_ = what + " at byte " + std::to_string(i_) + ", near '" + text_->substr(from, 40) + "'";
    }
    return false;
  }
  bool AtEnd() const { return i_ >= text_->size(); }
  char Peek() const { return AtEnd() ? '\0' : (*text_)[i_]; }
  void SkipSpace() {
    while (!AtEnd() && (Peek() == ' ' || Peek() == '\t' || Peek() == '\n' || Peek() == '\r')) ++i_;
  }
  bool Literal(const char* word) {
    const std::string w(word);
    if (text_->compare(i_, w.size(), w) != 0) return Fail("bad literal");
    i_ += w.size();
    return true;
  }
  bool Digits() {
    if (!(Peek() >= '0' && Peek() <= '9')) return Fail("digit expected");
    while (Peek() >= '0' && Peek() <= '9') ++i_;
    return true;
  }
  bool Number() {
    if (Peek() == '-') ++i_;
    if (Peek() == '0') {
      ++i_;
      if (Peek() >= '0' && Peek() <= '9') return Fail("leading zero in a number");
    } else if (!Digits()) {
      return false;
    }
    if (Peek() == '.') {
      ++i_;
      if (!Digits()) return false;
    }
    if (Peek() == 'e' || Peek() == 'E') {
      ++i_;
      if (Peek() == '+' || Peek() == '-') ++i_;
      if (!Digits()) return false;
    }
    return true;
  }
  bool Hex4(unsigned* value) {
    *value = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = Peek();
      unsigned digit;
      if (c >= '0' && c <= '9') {
        digit = static_cast<unsigned>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        digit = static_cast<unsigned>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        digit = static_cast<unsigned>(c - 'A' + 10);
      } else {
        return Fail("bad \\u escape");
      }
      *value = *value * 16 + digit;
      ++i_;
    }
    return true;
  }
  // One UTF-8 sequence (RFC 3629), appended to `out`.
  bool Utf8(std::string* out) {
    const auto byte = [&](std::size_t k) {
      return k < text_->size() ? static_cast<unsigned char>((*text_)[k]) : 0u;
    };
    const unsigned lead = byte(i_);
    std::size_t length;
    unsigned lo = 0x80, hi = 0xBF;
    if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) lo = 0xA0;
      if (lead == 0xED) hi = 0x9F;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) lo = 0x90;
      if (lead == 0xF4) hi = 0x8F;
    } else {
      return Fail("invalid UTF-8");
    }
    if (byte(i_ + 1) < lo || byte(i_ + 1) > hi) return Fail("invalid UTF-8");
    for (std::size_t k = 2; k < length; ++k) {
      if (byte(i_ + k) < 0x80 || byte(i_ + k) > 0xBF) return Fail("invalid UTF-8");
    }
    out->append(*text_, i_, length);
    i_ += length;
    return true;
  }
  bool String(std::string* out) {
    ++i_;  // the opening quote
    while (true) {
      if (AtEnd()) return Fail("unterminated string");
      const unsigned char c = static_cast<unsigned char>(Peek());
      if (c == '"') {
        ++i_;
        return true;
      }
      if (c < 0x20) return Fail("raw control character in a string");
      if (c >= 0x80) {
        if (!Utf8(out)) return false;
        continue;
      }
      if (c != '\\') {
        out->push_back(static_cast<char>(c));
        ++i_;
        continue;
      }
      ++i_;
      const char e = Peek();
      ++i_;
      if (e == 'u') {
        unsigned code;
        if (!Hex4(&code)) return false;
        if (code >= 0xD800 && code <= 0xDBFF) {  // a surrogate pair
          unsigned low;
          if (Peek() != '\\' || (++i_, Peek() != 'u')) return Fail("lone high surrogate");
          ++i_;
          if (!Hex4(&low) || low < 0xDC00 || low > 0xDFFF) return Fail("bad low surrogate");
        } else if (code >= 0xDC00 && code <= 0xDFFF) {
          return Fail("lone low surrogate");
        }
        out->append("\\u");  // the decoded value does not matter for the checks
        continue;
      }
      if (std::string("\"\\/bfnrt").find(e) == std::string::npos || e == '\0') {
        return Fail("bad escape");
      }
      out->push_back(e);
    }
  }
  bool Value(int depth) {
    if (depth > 200) return Fail("nested too deeply");
    SkipSpace();
    const char c = Peek();
    if (c == '{') {
      ++i_;
      std::set<std::string> keys;
      SkipSpace();
      if (Peek() == '}') {
        ++i_;
        return true;
      }
      while (true) {
        SkipSpace();
        if (Peek() != '"') return Fail("key expected");
        std::string key;
        if (!String(&key)) return false;
        if (!keys.insert(key).second) return Fail("duplicate key '" + key + "'");
        SkipSpace();
        if (Peek() != ':') return Fail("':' expected");
        ++i_;
        if (!Value(depth + 1)) return false;
        SkipSpace();
        if (Peek() == ',') {
          ++i_;
          continue;
        }
        if (Peek() == '}') {
          ++i_;
          return true;
        }
        return Fail("',' or '}' expected");
      }
    }
    if (c == '[') {
      ++i_;
      SkipSpace();
      if (Peek() == ']') {
        ++i_;
        return true;
      }
      while (true) {
        if (!Value(depth + 1)) return false;
        SkipSpace();
        if (Peek() == ',') {
          ++i_;
          continue;
        }
        if (Peek() == ']') {
          ++i_;
          return true;
        }
        return Fail("',' or ']' expected");
      }
    }
    if (c == '"') {
      std::string ignored;
      return String(&ignored);
    }
    if (c == 't') return Literal("true");
    if (c == 'f') return Literal("false");
    if (c == 'n') return Literal("null");
    if (c == '-' || (c >= '0' && c <= '9')) return Number();
    return Fail("value expected");
  }

  const std::string* text_ = nullptr;
  std::size_t i_ = 0;
  std::string error_;
};

// gtest-friendly: an empty string when `text` is strict JSON, else the error.
inline std::string StrictJsonError(const std::string& text) {
  StrictJsonChecker checker;
  return checker.Check(text) ? std::string() : checker.error();
}

}  // namespace posebudget::testing
