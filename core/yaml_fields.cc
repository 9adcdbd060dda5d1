#include "core/yaml_fields.h"

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/yaml_tree.h"

namespace clrvis {
namespace {

std::string Join(const std::string& prefix, const char* key) {
  return prefix.empty() ? std::string(key) : prefix + "." + key;
}

std::string Shown(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

}  // namespace

YamlFields::YamlFields(const YAML::Node& node, std::string file, std::string prefix)
    : node_(node), file_(std::move(file)), prefix_(std::move(prefix)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    first_error_ = InvalidArgument(file_ + ":" + std::to_string(node_.Mark().line + 1) +
                                   ": field '" + (prefix_.empty() ? "<top>" : prefix_) +
                                   "': expected a mapping of fields, got " + Shown(node_));
  }
}

std::string YamlFields::Where(const char* key) const {
  std::string where = file_;
  if (node_ && node_.IsMap() && node_[key]) {
    where += ":" + std::to_string(node_[key].Mark().line + 1);
  }
  return where + ": field '" + Join(prefix_, key) + "'";
}

void YamlFields::Fail(const YAML::Node& at, const char* key, const std::string& what) {
  if (!first_error_.ok()) return;
  first_error_ = InvalidArgument(file_ + ":" + std::to_string(at.Mark().line + 1) + ": field '" +
                                 Join(prefix_, key) + "': " + what);
}

template <typename T>
void YamlFields::ReadScalar(const char* key, T* out, const char* expected) {
  known_.insert(key);
  if (!node_ || !node_.IsMap()) return;
  YAML::Node value = node_[key];
  if (!value) return;
  if (!value.IsScalar()) {
    Fail(value, key, std::string("expected ") + expected + ", got " + Shown(value));
    return;
  }
  T parsed{};
  if (!YAML::convert<T>::decode(value, parsed)) {
    Fail(value, key, std::string("expected ") + expected + ", got " + Shown(value));
    return;
  }
  *out = parsed;
}

void YamlFields::Read(const char* key, bool* out) { ReadScalar(key, out, "true or false"); }
void YamlFields::Read(const char* key, int* out) { ReadScalar(key, out, "an integer"); }
void YamlFields::Read(const char* key, int64_t* out) { ReadScalar(key, out, "an integer"); }
void YamlFields::Read(const char* key, uint64_t* out) {
  ReadScalar(key, out, "a non-negative integer");
}
void YamlFields::Read(const char* key, double* out) { ReadScalar(key, out, "a number"); }
void YamlFields::Read(const char* key, std::string* out) { ReadScalar(key, out, "a string"); }

void YamlFields::ReadChoice(const char* key, const std::vector<std::string>& names, size_t* index) {
  known_.insert(key);
  if (!node_ || !node_.IsMap()) return;
  YAML::Node value = node_[key];
  if (!value) return;
  if (value.IsScalar()) {
    for (size_t k = 0; k < names.size(); ++k) {
      if (names[k] == value.Scalar()) {
        *index = k;
        return;
      }
    }
  }
  std::string expected = "one of";
  for (size_t k = 0; k < names.size(); ++k) expected += (k ? ", " : " ") + names[k];
  Fail(value, key, "expected " + expected + ", got " + Shown(value));
}

void YamlFields::Read(const char* key, std::vector<int>* out) {
  known_.insert(key);
  if (!node_ || !node_.IsMap()) return;
  YAML::Node value = node_[key];
  if (!value) return;
  std::vector<int> parsed;
  bool good = value.IsSequence();
  for (size_t i = 0; good && i < value.size(); ++i) {
    int item = 0;
    good = value[i].IsScalar() && YAML::convert<int>::decode(value[i], item);
    parsed.push_back(item);
  }
  if (!good) {
    Fail(value, key, "expected a list of integers, like [64, 64], got " + Shown(value));
    return;
  }
  *out = std::move(parsed);
}

void YamlFields::Read(const char* key, std::vector<std::string>* out) {
  known_.insert(key);
  if (!node_ || !node_.IsMap()) return;
  YAML::Node value = node_[key];
  if (!value) return;
  std::vector<std::string> parsed;
  bool good = value.IsSequence();
  for (size_t i = 0; good && i < value.size(); ++i) {
    good = value[i].IsScalar();
    if (good) parsed.push_back(value[i].Scalar());
  }
  if (!good) {
    Fail(value, key, "expected a list of strings, like [\"10.0.0.5\"], got " + Shown(value));
    return;
  }
  *out = std::move(parsed);
}

YamlFields YamlFields::Section(const char* key) {
  known_.insert(key);
  YAML::Node child;
  if (node_ && node_.IsMap() && node_[key]) child = node_[key];
  return YamlFields(child, file_, Join(prefix_, key));
}

void YamlFields::Merge(const Status& status) {
  if (first_error_.ok() && !status.ok()) first_error_ = status;
}

Status YamlFields::Finish() {
  if (!first_error_.ok()) return first_error_;
  if (!node_ || !node_.IsMap()) return Status::Ok();
  for (const auto& item : node_) {
    const std::string key = item.first.as<std::string>();
    if (known_.count(key) == 0) {
      std::string allowed;
      for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
      // fields an older config may still use
      static const std::map<std::string, std::string> kRenamed = {
          {"steps_per_iteration", "steps_per_round"}, {"rollout_timeout_s", "progress_deadline_s"}};
      const auto renamed = kRenamed.find(key);
      const std::string hint = renamed != kRenamed.end() && known_.count(renamed->second) != 0
                                   ? "; it is called '" + renamed->second + "' now"
                                   : "";
      return InvalidArgument(file_ + ":" + std::to_string(item.first.Mark().line + 1) +
                             ": unknown field '" + Join(prefix_, key.c_str()) +
                             "' (known fields here: " + allowed + ")" + hint);
    }
  }
  return Status::Ok();
}

StatusOr<YAML::Node> LoadYamlFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound("cannot open config file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return LoadYamlText(text.str(), path);
}

StatusOr<YAML::Node> LoadYamlText(const std::string& text, const std::string& what) {
  try {
    // the shape first (scalar keys, each once, no aliases): then nothing below throws on a
    // key and no walk of the graph is exponential
    CLRVIS_RETURN_IF_ERROR(CheckYamlTree(text, what));
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return InvalidArgument(what + ":" + std::to_string(e.mark.line + 1) +
                           ": YAML syntax error: " + e.msg);
  }
}

Status FieldError(const std::string& file, const std::string& field, const std::string& message) {
  return InvalidArgument(file + ": field '" + field + "': " + message);
}

}  // namespace clrvis
