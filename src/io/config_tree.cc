#include "io/config_tree.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "io/input_file.h"
#include "io/json_writer.h"
#include "io/number_format.h"

namespace posebudget {
namespace {

SourceMark MarkOf(const YAML::Mark& mark, const std::shared_ptr<const std::string>& file) {
  SourceMark m;
  m.file = file;
  m.line = mark.line >= 0 ? mark.line + 1 : 0;
  m.column = mark.column >= 0 ? mark.column + 1 : 0;
  return m;
}

// Counts the values a document holds once every alias is expanded, from the
// parser's events and before any tree is built: yaml-cpp shares an aliased
// node, but the ConfigNode tree copies it, so ten nested lists of ten
// aliases each (a 1 KB "alias bomb") would become 10^10 nodes. The count
// stops at the first alias (or value) that passes the limit, and names it.
class ExpansionCounter : public YAML::EventHandler {
 public:
  explicit ExpansionCounter(std::shared_ptr<const std::string> file) : file_(std::move(file)) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor, 0); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    Leaf(mark, anchor, value.size());
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = sizes_.find(anchor);
    if (it == sizes_.end()) {
      // The anchor is still open: the alias sits inside the node it names.
      throw ConfigError(MarkOf(mark, file_), "",
                        "alias *" + Name(anchor) + " refers to a node that contains it (a cycle)");
    }
    Add(mark, it->second, "alias *" + Name(anchor));
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }
  void OnAnchor(const YAML::Mark&, const std::string& name) override { pending_name_ = name; }

 private:
  struct Size {
    std::size_t nodes = 0;
    std::size_t bytes = 0;
  };
  struct Open_ {
    YAML::anchor_t anchor;
    Size size;
  };

  std::string Name(YAML::anchor_t anchor) const {
    const auto it = names_.find(anchor);
    return it != names_.end() ? it->second : std::to_string(anchor);
  }
  void Remember(YAML::anchor_t anchor) {
    if (anchor == YAML::NullAnchor) return;
    names_[anchor] = pending_name_;
    pending_name_.clear();
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor, std::size_t bytes) {
    Remember(anchor);
    const Size size{1, bytes};
    if (anchor != YAML::NullAnchor) sizes_[anchor] = size;
    Add(mark, size, "this value");
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Remember(anchor);
    Add(mark, Size{1, 0}, "this value");
    if (anchor != YAML::NullAnchor) anchored_.push_back(open_.size());
    open_.push_back({anchor, Size{1, 0}});
  }
  void Close() {
    const Open_ done = open_.back();
    open_.pop_back();
    if (done.anchor != YAML::NullAnchor) {
      anchored_.pop_back();
      sizes_[done.anchor] = done.size;
    }
  }
  // Adds `size` to the document and to every open anchored node (each of
  // which an alias may later copy whole).
  void Add(const YAML::Mark& mark, Size size, const std::string& what) {
    total_.nodes += size.nodes;
    total_.bytes += size.bytes;
    if (total_.nodes > kMaxConfigValues || total_.bytes > kMaxConfigTextBytes) {
      throw ConfigError(
          MarkOf(mark, file_), "",
          what + " expands the configuration past " +
              (total_.nodes > kMaxConfigValues
                   ? std::to_string(kMaxConfigValues) + " values"
                   : std::to_string(kMaxConfigTextBytes >> 20) + " MiB of text") +
              ", the limit for a configuration (YAML aliases are copied where they are used)");
    }
    for (const std::size_t i : anchored_) {
      open_[i].size.nodes += size.nodes;
      open_[i].size.bytes += size.bytes;
    }
  }

  std::shared_ptr<const std::string> file_;
  std::vector<Open_> open_;
  std::vector<std::size_t> anchored_;  // indices into open_ of the anchored nodes
  std::map<YAML::anchor_t, Size> sizes_;
  std::map<YAML::anchor_t, std::string> names_;
  std::string pending_name_;
  Size total_;
};

// Records where a document starts, and ignores the rest.
struct DocumentStart : YAML::EventHandler {
  YAML::Mark mark;
  void OnDocumentStart(const YAML::Mark& m) override { mark = m; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

ConfigNode Convert(const YAML::Node& node, const std::shared_ptr<const std::string>& file) {
  ConfigNode out;
  out.mark = MarkOf(node.Mark(), file);
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      out.kind = ConfigNode::Kind::kNull;
      break;
    case YAML::NodeType::Scalar:
      out.kind = ConfigNode::Kind::kScalar;
      out.scalar = node.Scalar();
      out.quoted = node.Tag() == "!";
      break;
    case YAML::NodeType::Sequence:
      out.kind = ConfigNode::Kind::kSequence;
      for (const YAML::Node& item : node) out.items.push_back(Convert(item, file));
      break;
    case YAML::NodeType::Map:
      out.kind = ConfigNode::Kind::kMap;
      for (const auto& entry : node) {
        const SourceMark key_mark = MarkOf(entry.first.Mark(), file);
        if (!entry.first.IsScalar()) {
          throw ConfigError(key_mark, "", "map keys must be plain names");
        }
        const std::string key = entry.first.Scalar();
        if (const ConfigNode* previous = out.Find(key)) {
          throw ConfigError(
              key_mark, key,
              "duplicate key (first at line " + std::to_string(previous->key_mark.line) + ")");
        }
        ConfigNode value = Convert(entry.second, file);
        value.key_mark = key_mark;
        if (value.kind == ConfigNode::Kind::kNull) value.mark = key_mark;
        out.entries.emplace_back(key, std::move(value));
      }
      break;
  }
  return out;
}

std::string KindName(const ConfigNode& node) {
  switch (node.kind) {
    case ConfigNode::Kind::kNull:
      return "nothing";
    case ConfigNode::Kind::kScalar:
      return "'" + node.scalar + "'";
    case ConfigNode::Kind::kSequence:
      return "a list";
    case ConfigNode::Kind::kMap:
      return "a map";
  }
  return "?";
}

}  // namespace

std::string SourceMark::ToString() const {
  std::string text = file ? *file : std::string("<config>");
  if (line > 0) text += ":" + std::to_string(line) + ":" + std::to_string(column);
  return text;
}

ConfigError::ConfigError(const SourceMark& mark, const std::string& key_path,
                         const std::string& message)
    : InputError(mark.ToString() + ": " + (key_path.empty() ? "" : key_path + ": ") + message) {}

const ConfigNode* ConfigNode::Find(const std::string& key) const {
  for (const auto& entry : entries)
    if (entry.first == key) return &entry.second;
  return nullptr;
}

ConfigNode* ConfigNode::Find(const std::string& key) {
  for (auto& entry : entries)
    if (entry.first == key) return &entry.second;
  return nullptr;
}

ConfigNode& ConfigNode::Set(const std::string& key, ConfigNode value) {
  kind = Kind::kMap;
  if (ConfigNode* existing = Find(key)) {
    *existing = std::move(value);
    return *existing;
  }
  entries.emplace_back(key, std::move(value));
  return entries.back().second;
}

ConfigNode ConfigNode::Scalar(std::string text) {
  ConfigNode node;
  node.kind = Kind::kScalar;
  node.scalar = std::move(text);
  return node;
}

ConfigNode ConfigNode::Map() {
  ConfigNode node;
  node.kind = Kind::kMap;
  return node;
}

ConfigNode ConfigNode::Sequence() {
  ConfigNode node;
  node.kind = Kind::kSequence;
  return node;
}

ConfigNode ParseConfigText(const std::string& text, const std::string& file_name) {
  const auto file = std::make_shared<const std::string>(file_name);
  YAML::Node root;
  try {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    ExpansionCounter counter(file);
    parser.HandleNextDocument(counter);  // YAML::Load reads the first document too
    // A second document would be ignored without a word.
    DocumentStart second;
    if (parser.HandleNextDocument(second)) {
      throw ConfigError(MarkOf(second.mark, file), "",
                        "a second YAML document ('---'): a configuration file holds one");
    }
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(MarkOf(e.mark, file), "", "YAML syntax error: " + e.msg);
  }
  ConfigNode node = Convert(root, file);
  if (node.kind == ConfigNode::Kind::kNull) node.mark = SourceMark{file, 1, 1};
  return node;
}

ConfigNode LoadConfigFile(const std::string& path) {
  std::string content, problem;
  if (!ReadInputFile(path, &content, &problem)) {
    throw ConfigError(SourceMark{std::make_shared<const std::string>(path), 0, 0}, "",
                      "cannot open file: " + problem);
  }
  return ParseConfigText(content, path);
}

void MergeConfig(ConfigNode* base, const ConfigNode& overlay,
                 const std::function<bool(const ConfigNode&)>& replace_whole) {
  MergeConfig(base, overlay, replace_whole, {}, "");
}

namespace {

void RemoveKey(ConfigNode* map, const std::string& key) {
  map->entries.erase(
      std::remove_if(map->entries.begin(), map->entries.end(),
                     [&](const std::pair<std::string, ConfigNode>& e) { return e.first == key; }),
      map->entries.end());
}

// Drops from `base` what `overlay` replaces by naming an alternative.
void ApplyAlternatives(ConfigNode* base, const ConfigNode& overlay, const AlternativeKeys& rule) {
  auto names_any = [&](const std::vector<std::string>& keys) {
    for (const std::string& key : keys)
      if (overlay.Find(key)) return true;
    return false;
  };
  for (std::size_t c = 0; c < rule.choices.size(); ++c) {
    if (!names_any(rule.choices[c])) continue;
    for (std::size_t other = 0; other < rule.choices.size(); ++other) {
      if (other == c) continue;
      for (const std::string& key : rule.choices[other])
        if (!overlay.Find(key)) RemoveKey(base, key);
    }
  }
  if (rule.selector.empty()) return;
  const ConfigNode* set = overlay.Find(rule.selector);
  const ConfigNode* was = base->Find(rule.selector);
  const bool changed = set && (!was || was->kind != set->kind || was->scalar != set->scalar);
  if (!changed) return;
  for (const std::string& key : rule.dependents)
    if (!overlay.Find(key)) RemoveKey(base, key);
}

}  // namespace

void MergeConfig(ConfigNode* base, const ConfigNode& overlay,
                 const std::function<bool(const ConfigNode&)>& replace_whole,
                 const std::vector<AlternativeKeys>& alternatives, const std::string& path) {
  if (base->kind != ConfigNode::Kind::kMap || overlay.kind != ConfigNode::Kind::kMap ||
      (replace_whole && replace_whole(overlay))) {
    const SourceMark key_mark = base->key_mark;
    *base = overlay;
    if (key_mark.line > 0 && base->key_mark.line == 0) base->key_mark = key_mark;
    return;
  }
  for (const AlternativeKeys& rule : alternatives)
    if (rule.map_path == path) ApplyAlternatives(base, overlay, rule);
  for (const auto& [key, value] : overlay.entries) {
    if (ConfigNode* existing = base->Find(key)) {
      MergeConfig(existing, value, replace_whole, alternatives,
                  path.empty() ? key : path + "." + key);
    } else {
      base->entries.emplace_back(key, value);
    }
  }
}

std::string ConfigToJson(const ConfigNode& node, int indent) {
  const std::string pad(indent + 2, ' ');
  const std::string close_pad(indent, ' ');
  switch (node.kind) {
    case ConfigNode::Kind::kNull:
      return "null";
    case ConfigNode::Kind::kScalar: {
      // Only an unquoted scalar can be a number or a boolean (readers record
      // every text value quoted). A number goes out bare only in JSON's own
      // syntax: a YAML number such as 0123, +1, 1. or .5 is written as its
      // value in shortest form instead, so the manifest always parses.
      double number;
      if (!node.quoted && ParseNumber(node.scalar, &number)) {
        return IsJsonNumber(node.scalar) ? node.scalar : FormatNumber(number);
      }
      if (!node.quoted && (node.scalar == "true" || node.scalar == "false")) return node.scalar;
      return JsonWriter::Quote(node.scalar);
    }
    case ConfigNode::Kind::kSequence: {
      if (node.items.empty()) return "[]";
      std::string out = "[\n";
      for (std::size_t i = 0; i < node.items.size(); ++i) {
        out += pad + ConfigToJson(node.items[i], indent + 2);
        out += i + 1 < node.items.size() ? ",\n" : "\n";
      }
      return out + close_pad + "]";
    }
    case ConfigNode::Kind::kMap: {
      if (node.entries.empty()) return "{}";
      std::string out = "{\n";
      for (std::size_t i = 0; i < node.entries.size(); ++i) {
        out += pad + JsonWriter::Quote(node.entries[i].first) + ": " +
               ConfigToJson(node.entries[i].second, indent + 2);
        out += i + 1 < node.entries.size() ? ",\n" : "\n";
      }
      return out + close_pad + "}";
    }
  }
  return "null";
}

// ---------------------------------------------------------------- rules

std::string NumberRule::Describe() const {
  std::string text = integer ? "an integer" : "a number";
  if (min && max) return text + " in [" + FormatNumber(*min) + ", " + FormatNumber(*max) + "]";
  if (greater_than && max) {
    return text + " in (" + FormatNumber(*greater_than) + ", " + FormatNumber(*max) + "]";
  }
  if (min) return text + " >= " + FormatNumber(*min);
  if (greater_than) return text + " > " + FormatNumber(*greater_than);
  if (max) return text + " <= " + FormatNumber(*max);
  return text;
}

bool NumberRule::Accepts(double value) const {
  if (integer && value != std::floor(value)) return false;
  if (min && value < *min) return false;
  if (max && value > *max) return false;
  if (greater_than && !(value > *greater_than)) return false;
  return true;
}

NumberRule AtLeast(double min) {
  NumberRule rule;
  rule.min = min;
  return rule;
}

NumberRule GreaterThan(double bound) {
  NumberRule rule;
  rule.greater_than = bound;
  return rule;
}

NumberRule InRange(double min, double max) {
  NumberRule rule;
  rule.min = min;
  rule.max = max;
  return rule;
}

NumberRule Within(double magnitude, NumberRule rule) {
  rule.max = rule.max ? std::min(*rule.max, magnitude) : magnitude;
  if (!rule.greater_than) rule.min = rule.min ? std::max(*rule.min, -magnitude) : -magnitude;
  return rule;
}

NumberRule IntegerAtLeast(double min) {
  NumberRule rule = AtLeast(min);
  rule.integer = true;
  return rule;
}

// ---------------------------------------------------------------- reader

ConfigReader::ConfigReader(const ConfigNode& node, std::string path, ConfigNode* resolved)
    : node_(&node),
      path_(std::move(path)),
      resolved_(resolved),
      known_(std::make_shared<std::vector<std::string>>()) {
  if (node.kind != ConfigNode::Kind::kMap) {
    throw ConfigError(node.mark, path_, "expected a map of keys, got " + KindName(node));
  }
  if (resolved_ && resolved_->kind != ConfigNode::Kind::kMap) *resolved_ = ConfigNode::Map();
}

std::string ConfigReader::KeyPath(const std::string& key) const {
  if (path_.empty()) return key;
  if (key.empty()) return path_;
  return path_ + "." + key;
}

void ConfigReader::Fail(const std::string& key, const std::string& message) const {
  const ConfigNode* value = key.empty() ? nullptr : node_->Find(key);
  throw ConfigError(value ? value->mark : node_->mark, KeyPath(key), message);
}

bool ConfigReader::Has(const std::string& key) const {
  known_->push_back(key);
  // A key written with no value counts as present: reading it then fails
  // with "got nothing" instead of silently taking the default.
  return node_->Find(key) != nullptr;
}

const ConfigNode* ConfigReader::Node(const std::string& key) const {
  known_->push_back(key);
  return node_->Find(key);
}

const ConfigNode& ConfigReader::Require(const std::string& key) const {
  known_->push_back(key);
  const ConfigNode* value = node_->Find(key);
  if (!value) {
    // A misspelt key is the usual reason: point at it.
    for (const auto& [present, entry] : node_->entries) {
      if (EditDistance(present, key) <= std::max<int>(2, static_cast<int>(key.size()) / 3)) {
        throw ConfigError(entry.key_mark, KeyPath(present),
                          "unknown key; did you mean '" + key + "'?");
      }
    }
    throw ConfigError(node_->mark, KeyPath(key), "missing required key");
  }
  return *value;
}

const ConfigNode& ConfigReader::RequireScalar(const std::string& key,
                                              const std::string& expected) const {
  const ConfigNode& value = Require(key);
  if (value.kind != ConfigNode::Kind::kScalar) {
    throw ConfigError(value.mark, KeyPath(key),
                      "expected " + expected + ", got " + KindName(value));
  }
  return value;
}

void ConfigReader::Record(const std::string& key, ConfigNode value) const {
  if (resolved_) resolved_->Set(key, std::move(value));
}

double ConfigReader::ParseWithRule(const std::string& key, const ConfigNode& value,
                                   const NumberRule& rule) const {
  double number = 0.0;
  if (value.kind != ConfigNode::Kind::kScalar || !ParseNumber(value.scalar, &number) ||
      !rule.Accepts(number)) {
    throw ConfigError(value.mark, KeyPath(key),
                      "expected " + rule.Describe() + ", got " + KindName(value));
  }
  return number;
}

double ConfigReader::Number(const std::string& key, const NumberRule& rule) const {
  const ConfigNode& value = Require(key);
  const double number = ParseWithRule(key, value, rule);
  Record(key, ConfigNode::Scalar(FormatNumber(number)));
  return number;
}

double ConfigReader::Number(const std::string& key, double fallback, const NumberRule& rule) const {
  if (!Has(key)) {
    Record(key, ConfigNode::Scalar(FormatNumber(fallback)));
    return fallback;
  }
  return Number(key, rule);
}

long long ConfigReader::Integer(const std::string& key, const NumberRule& rule) const {
  NumberRule integer_rule = rule;
  integer_rule.integer = true;
  const double number = Number(key, integer_rule);
  if (std::abs(number) > 9.0e15) Fail(key, "integer out of range");
  return static_cast<long long>(number);
}

long long ConfigReader::Integer(const std::string& key, long long fallback,
                                const NumberRule& rule) const {
  if (!Has(key)) {
    Record(key, ConfigNode::Scalar(std::to_string(fallback)));
    return fallback;
  }
  return Integer(key, rule);
}

std::uint64_t ConfigReader::Unsigned64(const std::string& key, std::uint64_t fallback) const {
  if (!Has(key)) {
    Record(key, ConfigNode::Scalar(std::to_string(fallback)));
    return fallback;
  }
  const ConfigNode& value = Require(key);
  const std::string expected = "an integer in [0, 18446744073709551615]";
  std::uint64_t number = 0;
  bool ok =
      value.kind == ConfigNode::Kind::kScalar && !value.scalar.empty() && value.scalar.size() <= 20;
  for (std::size_t i = 0; ok && i < value.scalar.size(); ++i) {
    const char c = value.scalar[i];
    const std::uint64_t digit = static_cast<std::uint64_t>(c - '0');
    if (c < '0' || c > '9' || number > (UINT64_MAX - digit) / 10) {
      ok = false;
    } else {
      number = number * 10 + digit;
    }
  }
  if (!ok) {
    throw ConfigError(value.mark, KeyPath(key),
                      "expected " + expected + ", got " + KindName(value));
  }
  Record(key, ConfigNode::Scalar(std::to_string(number)));
  return number;
}

bool ConfigReader::Boolean(const std::string& key) const {
  const ConfigNode& value = RequireScalar(key, "true or false");
  if (value.scalar != "true" && value.scalar != "false") {
    throw ConfigError(value.mark, KeyPath(key), "expected true or false, got " + KindName(value));
  }
  Record(key, ConfigNode::Scalar(value.scalar));
  return value.scalar == "true";
}

bool ConfigReader::Boolean(const std::string& key, bool fallback) const {
  if (!Has(key)) {
    Record(key, ConfigNode::Scalar(fallback ? "true" : "false"));
    return fallback;
  }
  return Boolean(key);
}

std::string ConfigReader::String(const std::string& key) const {
  const ConfigNode& value = RequireScalar(key, "a text value");
  ConfigNode recorded = ConfigNode::Scalar(value.scalar);
  recorded.quoted = true;
  Record(key, recorded);
  return value.scalar;
}

std::string ConfigReader::String(const std::string& key, const std::string& fallback) const {
  if (!Has(key)) {
    ConfigNode recorded = ConfigNode::Scalar(fallback);
    recorded.quoted = true;
    Record(key, recorded);
    return fallback;
  }
  return String(key);
}

std::string ConfigReader::Choice(const std::string& key,
                                 const std::vector<std::string>& choices) const {
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  const ConfigNode& value = RequireScalar(key, "one of " + list);
  if (std::find(choices.begin(), choices.end(), value.scalar) == choices.end()) {
    std::string message = "expected one of " + list + ", got " + KindName(value);
    for (const std::string& c : choices) {
      if (EditDistance(c, value.scalar) <= 2) {
        message += " (did you mean '" + c + "'?)";
        break;
      }
    }
    throw ConfigError(value.mark, KeyPath(key), message);
  }
  Record(key, ConfigNode::Scalar(value.scalar));
  return value.scalar;
}

std::string ConfigReader::Choice(const std::string& key, const std::vector<std::string>& choices,
                                 const std::string& fallback) const {
  if (!Has(key)) {
    Record(key, ConfigNode::Scalar(fallback));
    return fallback;
  }
  return Choice(key, choices);
}

std::vector<double> ConfigReader::Numbers(const std::string& key, int count,
                                          const NumberRule& rule) const {
  const ConfigNode& value = Require(key);
  const std::string expected =
      (count >= 0 ? "a list of " + std::to_string(count) + " numbers" : "a list of numbers");
  if (value.kind != ConfigNode::Kind::kSequence ||
      (count >= 0 && static_cast<int>(value.items.size()) != count)) {
    std::string got = KindName(value);
    if (value.kind == ConfigNode::Kind::kSequence)
      got = "a list of " + std::to_string(value.items.size());
    throw ConfigError(value.mark, KeyPath(key), "expected " + expected + ", got " + got);
  }
  std::vector<double> numbers;
  ConfigNode recorded = ConfigNode::Sequence();
  for (std::size_t i = 0; i < value.items.size(); ++i) {
    numbers.push_back(ParseWithRule(key + "[" + std::to_string(i) + "]", value.items[i], rule));
    recorded.items.push_back(ConfigNode::Scalar(FormatNumber(numbers.back())));
  }
  Record(key, recorded);
  return numbers;
}

ConfigReader ConfigReader::Map(const std::string& key) const {
  const ConfigNode& value = Require(key);
  ConfigNode* child = nullptr;
  if (resolved_) child = &resolved_->Set(key, ConfigNode::Map());
  return ConfigReader(value, KeyPath(key), child);
}

std::optional<ConfigReader> ConfigReader::OptionalMap(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return Map(key);
}

void ConfigReader::ReadMap(const std::string& key,
                           const std::function<void(const ConfigReader&)>& read) const {
  const ConfigReader child = Map(key);
  read(child);
  child.Finish();
}

bool ConfigReader::ReadOptionalMap(const std::string& key,
                                   const std::function<void(const ConfigReader&)>& read) const {
  if (!Has(key)) return false;
  ReadMap(key, read);
  return true;
}

int ConfigReader::SequenceSize(const std::string& key) const {
  const ConfigNode& value = Require(key);
  if (value.kind != ConfigNode::Kind::kSequence) {
    throw ConfigError(value.mark, KeyPath(key), "expected a list, got " + KindName(value));
  }
  return static_cast<int>(value.items.size());
}

void ConfigReader::ForEachMap(const std::string& key,
                              const std::function<void(const ConfigReader&, int)>& read) const {
  const int count = SequenceSize(key);
  const ConfigNode& value = *node_->Find(key);
  ConfigNode* sequence = nullptr;
  if (resolved_) sequence = &resolved_->Set(key, ConfigNode::Sequence());
  for (int i = 0; i < count; ++i) {
    ConfigNode* child = nullptr;
    if (sequence) {
      sequence->items.push_back(ConfigNode::Map());
      child = &sequence->items.back();
    }
    const ConfigReader reader(value.items[i], KeyPath(key) + "[" + std::to_string(i) + "]", child);
    read(reader, i);
    reader.Finish();
  }
}

int ConfigReader::Alternative(const std::vector<std::vector<std::string>>& choices) const {
  int given = -1;
  std::string given_key;
  for (std::size_t c = 0; c < choices.size(); ++c) {
    for (const std::string& key : choices[c]) {
      if (!node_->Find(key)) continue;
      if (given >= 0 && given != static_cast<int>(c)) {
        Fail(key, "'" + key + "' and '" + given_key +
                      "' are alternatives: give one of them (an override that names one "
                      "replaces the other)");
      }
      given = static_cast<int>(c);
      given_key = key;
    }
  }
  return given;
}

void ConfigReader::Finish() const {
  std::set<std::string> known(known_->begin(), known_->end());
  for (const auto& [key, value] : node_->entries) {
    if (known.count(key)) continue;
    std::string best;
    int best_distance = 1 << 20;
    for (const std::string& candidate : known) {
      const int d = EditDistance(key, candidate);
      if (d < best_distance) {
        best_distance = d;
        best = candidate;
      }
    }
    std::string message = "unknown key";
    const int limit = std::max<int>(2, static_cast<int>(key.size()) / 3);
    if (!best.empty() && best_distance <= limit) {
      message += "; did you mean '" + best + "'?";
    } else if (!known.empty()) {
      message += "; valid keys here: ";
      bool first = true;
      for (const std::string& k : known) {
        message += (first ? "" : ", ") + k;
        first = false;
      }
    }
    throw ConfigError(value.key_mark, KeyPath(key), message);
  }
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int substitution = previous[j - 1] + (a[i - 1] != b[j - 1]);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

}  // namespace posebudget
