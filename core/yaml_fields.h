// YamlFields: reads the fields of one YAML mapping into typed values, with errors that name
// the file, the line, the dotted field path and what was expected.
//
// Usage: construct over a mapping, call Read()/Section() once per known key, then Finish().
// Finish() reports the first type error, or else the first key that was never asked for (a
// misspelt field is an error, never silently ignored). A key that is absent keeps the value
// the struct already had: the struct's defaults are the documented defaults. Not thread-safe;
// one reader per mapping.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/status.h"

namespace clrvis {

class YamlFields {
 public:
  // `node` must be a mapping (or null, meaning empty); `prefix` is the dotted path of the
  // mapping ("ppo"), empty at the top level.
  YamlFields(const YAML::Node& node, std::string file, std::string prefix);

  void Read(const char* key, bool* out);
  void Read(const char* key, int* out);
  void Read(const char* key, int64_t* out);
  void Read(const char* key, uint64_t* out);
  void Read(const char* key, double* out);
  void Read(const char* key, std::string* out);
  void Read(const char* key, std::vector<int>* out);
  void Read(const char* key, std::vector<std::string>* out);
  // One of `names` (a config's enum): *index becomes the position of the name given; any other
  // value is an error that lists the names.
  void ReadChoice(const char* key, const std::vector<std::string>& names, size_t* index);
  template <typename E>
  void Read(const char* key, E* out, const std::vector<std::pair<std::string, E>>& choices) {
    std::vector<std::string> names;
    size_t index = choices.size();
    for (const auto& [name, value] : choices) {
      names.push_back(name);
      if (value == *out) index = names.size() - 1;
    }
    ReadChoice(key, names, &index);
    if (index < choices.size()) *out = choices[index].second;
  }

  // A nested mapping, read by its own YamlFields. Returns a reader over an empty mapping
  // when the key is absent. The caller must call Finish() on it and pass that to Merge().
  YamlFields Section(const char* key);
  void Merge(const Status& status);

  Status Finish();

  const std::string& file() const { return file_; }
  // "file:line: field 'prefix.key'" for use in Validate() messages.
  std::string Where(const char* key) const;

 private:
  template <typename T>
  void ReadScalar(const char* key, T* out, const char* expected);
  void Fail(const YAML::Node& at, const char* key, const std::string& what);

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::set<std::string> known_;
  Status first_error_;
};

// Reads mapping `key` of `top` into *out with ReadFields(YamlFields*, T*), merging its errors.
template <typename T>
void ReadSection(YamlFields* top, const char* key, T* out) {
  YamlFields section = top->Section(key);
  ReadFields(&section, out);
  top->Merge(section.Finish());
}

// Loads a YAML file; the error names the file and the line of a syntax error.
StatusOr<YAML::Node> LoadYamlFile(const std::string& path);
// The same for YAML text; errors name `what` as they would a file.
StatusOr<YAML::Node> LoadYamlText(const std::string& text, const std::string& what);

// "file: field 'path': message" for Validate() functions.
Status FieldError(const std::string& file, const std::string& field, const std::string& message);

}  // namespace clrvis
