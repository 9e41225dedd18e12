#ifndef LRFCAL_CORE_INTERNAL_YAML_READER_H_
#define LRFCAL_CORE_INTERNAL_YAML_READER_H_

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <istream>
#include <string>
#include <vector>

namespace lrfcal {
namespace internal {

// The top-level mapping of a small YAML file (a sensor model, a ROS map),
// read strictly for the file readers: every key known and given once,
// numbers parsed as the CSV readers parse them (finite, no YAML '.inf'), and
// every error an InputError naming the file and the offending line.
class YamlMap {
 public:
  // Parses 'in'; throws InputError for a syntax error (with its line), an
  // empty document, a second document (after '---') or a top level that is
  // not a mapping.
  YamlMap(std::istream& in, std::string file_name);

  const std::string& file_name() const { return file_name_; }
  // 1-based line where this mapping starts; 0 for the top level, whose
  // missing keys are not tied to a line.
  int line() const { return line_; }

  // Throws for a key not in 'known' (listing them) or a repeated key.
  void CheckKeys(std::initializer_list<const char*> known) const;

  bool Has(const std::string& key) const;
  // 1-based line of the value of 'key' (of the key itself if it has no
  // value); 0 when absent.
  int Line(const std::string& key) const;

  // The value of 'key' as a finite number; throws if absent or not one.
  double Number(const std::string& key) const;
  // The value of 'key' as a text; throws if absent or not a scalar.
  std::string Text(const std::string& key) const;
  // A list of numbers, e.g. [1, 2, 3]; throws unless it has 'size' entries
  // (any number when 'size' is 0).
  std::vector<double> Numbers(const std::string& key, size_t size = 0) const;
  // A list of pairs, e.g. [[0, 0.02], [4, 0.1]].
  std::vector<std::pair<double, double>> Pairs(const std::string& key) const;
  // A nested mapping (e.g. 'guess: {x: 1}'), read by the same rules; its
  // missing keys name the line it starts on. Throws unless it is a mapping.
  YamlMap Mapping(const std::string& key) const;
  // A list of mappings (e.g. 'sensors: [- name: a ...]'); throws unless
  // 'key' is a list and every entry a mapping.
  std::vector<YamlMap> Mappings(const std::string& key) const;

  // Throws InputError at the line of 'key' with "key: problem".
  [[noreturn]] void Fail(const std::string& key,
                         const std::string& problem) const;

 private:
  // A nested mapping 'node' of 'file_name'.
  YamlMap(const YAML::Node& node, std::string file_name);

  YAML::Node Value(const std::string& key) const;
  [[noreturn]] void FailMissing(const std::string& key) const;
  double ScalarNumber(const YAML::Node& node, const std::string& what) const;
  [[noreturn]] void FailAt(const YAML::Node& node,
                           const std::string& problem) const;

  std::string file_name_;
  YAML::Node root_;
  int line_ = 0;
};

}  // namespace internal
}  // namespace lrfcal

#endif  // LRFCAL_CORE_INTERNAL_YAML_READER_H_
