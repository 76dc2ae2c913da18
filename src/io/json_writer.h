// A small JSON writer for manifests: objects and arrays with indentation,
// numbers in shortest round-trip form, strings escaped.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace posebudget {

// True when `text` is a number in JSON's grammar: -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)?
bool IsJsonNumber(const std::string& text);

class JsonWriter {
 public:
  JsonWriter& BeginObject(const std::string& key = "");
  JsonWriter& EndObject();
  JsonWriter& BeginArray(const std::string& key = "");
  JsonWriter& EndArray();
  JsonWriter& String(const std::string& key, const std::string& value);
  // A finite value in shortest round-trip form; null otherwise.
  JsonWriter& Number(const std::string& key, double value);
  JsonWriter& Integer(const std::string& key, std::int64_t value);
  JsonWriter& Boolean(const std::string& key, bool value);
  // Pre-formatted JSON (e.g. ConfigToJson output) under `key`.
  JsonWriter& Raw(const std::string& key, const std::string& json);
  // Array elements.
  JsonWriter& String(const std::string& value) { return String("", value); }

  std::string str() const { return out_ + "\n"; }
  // A JSON string: quotes, backslashes and control characters escaped, and
  // bytes that are not valid UTF-8 replaced by U+FFFD, so the result is
  // always valid JSON (RFC 8259) whatever the text (e.g. a file name).
  static std::string Quote(const std::string& text);

 private:
  void Prefix(const std::string& key);
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written yet
};

}  // namespace posebudget
