#include "core/internal/yaml_reader.h"

#include <cctype>
#include <cmath>
#include <set>
#include <vector>

#include "core/error.h"
#include "core/internal/limits.h"
#include "core/internal/text_fields.h"

namespace lrfcal {
namespace internal {
namespace {

// yaml-cpp's marks are 0-based, and -1 for nodes it made up (a null value).
int LineOf(const YAML::Mark& mark) {
  return mark.line >= 0 ? mark.line + 1 : 0;
}

// The line of a second document's '---' marker: one after any content
// (a line neither blank, a comment nor a directive). yaml-cpp's LoadAll
// would find it too, but loops forever on some malformed text (the
// fuzzers' 30 bytes '!fov_de.inf60, s04LX-UG{ful0}'), so Load reads the
// first document and this text scan finds a second; 0 if none.
int SecondDocumentLine(const std::string& text) {
  bool content = false;
  int number = 0;
  size_t start = 0;
  while (start < text.size()) {
    ++number;
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    const bool marker =
        line.compare(0, 3, "---") == 0 &&
        (line.size() == 3 || std::isspace(static_cast<unsigned char>(line[3])));
    if (marker && content) return number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (!marker && first != std::string::npos && line[first] != '#' &&
        line[first] != '%') {
      content = true;
    }
    start = end + 1;
  }
  return 0;
}

}  // namespace

YamlMap::YamlMap(std::istream& in, std::string file_name)
    : file_name_(std::move(file_name)) {
  // Binary bytes get the same message as in the text readers, rather than
  // whatever yaml-cpp makes of them; read line by line, so that a binary or
  // huge file fails at its first bad byte or beyond kMaxYamlBytes.
  std::string text, line;
  int line_number = 0;
  while (ReadTextLine(in, file_name_, line_number + 1, &line)) {
    ++line_number;
    if (text.size() + line.size() + 1 > kMaxYamlBytes) {
      throw InputError(file_name_, line_number,
                       "the file is larger than " +
                           std::to_string(kMaxYamlBytes >> 20) +
                           " MiB: not a YAML file of lrfcal's?");
    }
    text += line;
    text += '\n';
  }
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // e.msg is the problem without yaml-cpp's own "yaml-cpp: error at ...".
    throw InputError(file_name_, LineOf(e.mark), "YAML: " + e.msg);
  }
  // YAML::Load reads the first document and drops the rest unseen: a second
  // one after '---' (two configs pasted together, say) would be ignored.
  const int second = SecondDocumentLine(text);
  if (second > 0) {
    throw InputError(file_name_, second,
                     "a second YAML document ('---'): the file must hold "
                     "one");
  }
  if (!root_.IsDefined() || root_.IsNull()) {
    throw InputError(file_name_, 0, "empty YAML file");
  }
  if (!root_.IsMap()) {
    throw InputError(file_name_, LineOf(root_.Mark()),
                     "expected 'key: value' lines at the top level");
  }
}

YamlMap::YamlMap(const YAML::Node& node, std::string file_name)
    : file_name_(std::move(file_name)),
      root_(node),
      line_(LineOf(node.Mark())) {}

void YamlMap::CheckKeys(std::initializer_list<const char*> known) const {
  std::set<std::string> seen;
  // By value: yaml-cpp's iterators hand out temporaries.
  for (const auto& entry : root_) {
    const YAML::Node key = entry.first;
    if (!key.IsScalar()) FailAt(key, "a key must be a plain name");
    const std::string name = key.Scalar();
    bool is_known = false;
    std::string list;
    for (const char* k : known) {
      is_known = is_known || name == k;
      list += std::string(list.empty() ? "" : ", ") + k;
    }
    if (!is_known)
      FailAt(key, "unknown key '" + name + "' (known: " + list + ")");
    // yaml-cpp keeps both entries of a repeated key; which one wins would
    // be an accident.
    if (!seen.insert(name).second)
      FailAt(key, "key '" + name + "' given twice");
  }
}

bool YamlMap::Has(const std::string& key) const {
  return Value(key).IsDefined();
}

int YamlMap::Line(const std::string& key) const {
  for (const auto& entry : root_) {
    if (entry.first.IsScalar() && entry.first.Scalar() == key) {
      // A missing value's mark is where the next token starts.
      const int line = entry.second.IsNull() ? 0 : LineOf(entry.second.Mark());
      return line > 0 ? line : LineOf(entry.first.Mark());
    }
  }
  return 0;
}

YAML::Node YamlMap::Value(const std::string& key) const {
  const YAML::Node& root = root_;
  return root[key];
}

void YamlMap::FailMissing(const std::string& key) const {
  throw InputError(file_name_, line_, "missing key '" + key + "'");
}

void YamlMap::Fail(const std::string& key, const std::string& problem) const {
  throw InputError(file_name_, Line(key), key + ": " + problem);
}

void YamlMap::FailAt(const YAML::Node& node, const std::string& problem) const {
  throw InputError(file_name_, LineOf(node.Mark()), problem);
}

double YamlMap::ScalarNumber(const YAML::Node& node,
                             const std::string& what) const {
  if (!node.IsScalar()) FailAt(node, what + " must be a number");
  const std::string& text = node.Scalar();
  double value = 0.0;
  if (!ParseDouble(text, &value)) {
    FailAt(node, what + " '" + text + "' is not a number");
  }
  if (!std::isfinite(value)) FailAt(node, what + " is " + text);
  return value;
}

double YamlMap::Number(const std::string& key) const {
  const YAML::Node node = Value(key);
  if (!node.IsDefined()) FailMissing(key);
  if (node.IsNull()) Fail(key, "has no value");
  if (!node.IsScalar()) Fail(key, "must be a number");
  return ScalarNumber(node, key);
}

std::string YamlMap::Text(const std::string& key) const {
  const YAML::Node node = Value(key);
  if (!node.IsDefined()) FailMissing(key);
  if (node.IsNull()) Fail(key, "has no value");
  if (!node.IsScalar()) Fail(key, "must be a text");
  return node.Scalar();
}

std::vector<double> YamlMap::Numbers(const std::string& key,
                                     size_t size) const {
  const YAML::Node node = Value(key);
  if (!node.IsDefined()) FailMissing(key);
  const std::string want =
      size > 0 ? "a list of " + std::to_string(size) + " numbers"
               : std::string("a list of numbers");
  if (!node.IsSequence()) Fail(key, "must be " + want);
  if (size > 0 && node.size() != size) {
    Fail(key, "must be " + want + ", has " + std::to_string(node.size()));
  }
  std::vector<double> values;
  for (size_t i = 0; i < node.size(); ++i) {
    values.push_back(
        ScalarNumber(node[i], key + "[" + std::to_string(i) + "]"));
  }
  return values;
}

std::vector<std::pair<double, double>> YamlMap::Pairs(
    const std::string& key) const {
  const YAML::Node node = Value(key);
  if (!node.IsDefined()) FailMissing(key);
  if (!node.IsSequence()) Fail(key, "must be a list of [a, b] pairs");
  std::vector<std::pair<double, double>> pairs;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node pair = node[i];
    const std::string what = key + "[" + std::to_string(i) + "]";
    if (!pair.IsSequence() || pair.size() != 2) {
      FailAt(pair, what + " must be a pair [a, b]");
    }
    pairs.emplace_back(ScalarNumber(pair[0], what + "[0]"),
                       ScalarNumber(pair[1], what + "[1]"));
  }
  return pairs;
}

YamlMap YamlMap::Mapping(const std::string& key) const {
  const YAML::Node node = Value(key);
  if (!node.IsDefined()) FailMissing(key);
  if (node.IsNull()) Fail(key, "has no value");
  if (!node.IsMap()) Fail(key, "must be a mapping of 'key: value' entries");
  YamlMap map(node, file_name_);
  // An empty flow mapping '{}' has the mark of its key's line, too.
  if (map.line_ == 0) map.line_ = Line(key);
  return map;
}

std::vector<YamlMap> YamlMap::Mappings(const std::string& key) const {
  const YAML::Node node = Value(key);
  if (!node.IsDefined()) FailMissing(key);
  if (node.IsNull()) Fail(key, "has no value");
  if (!node.IsSequence()) Fail(key, "must be a list ('- key: value' entries)");
  std::vector<YamlMap> maps;
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node entry = node[i];
    if (!entry.IsMap()) {
      FailAt(entry, key + "[" + std::to_string(i) +
                        "] must be a mapping of 'key: value' entries");
    }
    maps.push_back(YamlMap(entry, file_name_));
  }
  return maps;
}

}  // namespace internal
}  // namespace lrfcal
