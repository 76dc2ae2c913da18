// A small strict JSON value (RFC 8259) for reading manifests and building
// chart specs: parse, navigate, build, serialise. Objects keep their keys in
// insertion order, so a serialised value is deterministic. Numbers keep the
// text they were read from (or were given), so re-serialising is exact.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace posebudget {

class JsonError : public std::runtime_error {
 public:
  JsonError(const std::string& file, int line, int column, const std::string& message)
      : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                           message) {}
};

class JsonValue {
 public:
  enum class Type { kNull, kBoolean, kNumber, kString, kArray, kObject };

  JsonValue() = default;      // null
  JsonValue(bool b);          // NOLINT: implicit for building specs
  JsonValue(int n);           // NOLINT
  JsonValue(std::int64_t n);  // NOLINT
  JsonValue(double x);        // NOLINT: shortest round-trip text; must be finite
  JsonValue(const char* s);   // NOLINT
  JsonValue(std::string s);   // NOLINT
  static JsonValue NumberText(const std::string& json_number);  // verbatim, e.g. "0.1718"
  static JsonValue MakeArray();
  static JsonValue MakeObject();

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }
  bool is_number() const { return type_ == Type::kNumber; }
  bool is_string() const { return type_ == Type::kString; }
  bool is_array() const { return type_ == Type::kArray; }
  bool is_object() const { return type_ == Type::kObject; }

  // Accessors throw std::runtime_error on a type mismatch.
  bool boolean() const;
  double number() const;
  const std::string& number_text() const;
  const std::string& string() const;
  // Array elements, or an object's member values (in order).
  const std::vector<JsonValue>& items() const;
  // An object's keys, parallel to items().
  const std::vector<std::string>& keys() const;

  // Object member or nullptr.
  const JsonValue* Find(const std::string& key) const;
  // A path of object keys ("resolved_study.spec.position_mm"); nullptr if
  // any step is missing or not an object.
  const JsonValue* FindPath(const std::string& dotted) const;
  // Sets (replaces or appends) an object member; the value must be an object.
  JsonValue& Set(const std::string& key, JsonValue value);
  // Appends to an array.
  JsonValue& Push(JsonValue value);

  // Compact JSON. '<', '>' and '&' in strings are written as \u escapes, so
  // the text can sit inside an HTML <script> element as it is.
  std::string Serialize() const;
  void SerializeTo(std::string& out) const;

 private:
  Type type_ = Type::kNull;
  bool boolean_ = false;
  std::string text_;               // number text or string
  std::vector<JsonValue> items_;   // array elements or object values
  std::vector<std::string> keys_;  // object keys
};

// Parses one JSON text (whitespace around it allowed, nothing else). Throws
// JsonError naming `file`, the line and the column.
JsonValue ParseJson(const std::string& text, const std::string& file);

// JSON string literal of `text` (with the HTML-safe escapes above).
std::string JsonQuote(const std::string& text);

}  // namespace posebudget
