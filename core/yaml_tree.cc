#include "core/yaml_tree.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <set>
#include <sstream>
#include <vector>

namespace clrvis {
namespace {

class TreeCheck : public YAML::EventHandler {
 public:
  explicit TreeCheck(std::string path) : path_(std::move(path)) {}
  const Status& status() const { return status_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) Fail(mark, "more than one YAML document (a config is one)");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Node(mark, anchor, nullptr);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Fail(mark, "an alias ('*name'): anchors and aliases are not supported here");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    Node(mark, anchor, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    const std::string prefix = Node(mark, anchor, nullptr);
    frames_.push_back({false, true, {}, prefix, {}});
  }
  void OnSequenceEnd() override { frames_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    const std::string prefix = Node(mark, anchor, nullptr);
    frames_.push_back({true, true, {}, prefix, {}});
  }
  void OnMapEnd() override { frames_.pop_back(); }

 private:
  struct Frame {
    bool map;
    bool want_key;               // a map's next node is a key
    std::set<std::string> keys;  // the keys seen so far
    std::string prefix;          // "a.b." for the map at a.b
    std::string key;             // the key whose value comes next
  };

  // Checks a node at its place and returns the field prefix of what it holds (for a map or a
  // sequence). `scalar` is the node's text when it is a scalar.
  std::string Node(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string* scalar) {
    if (anchor != YAML::NullAnchor) {
      Fail(mark, "an anchor ('&name'): anchors and aliases are not supported here");
    }
    if (frames_.empty()) return "";
    Frame& f = frames_.back();
    if (!f.map) return f.prefix;
    if (f.want_key) {
      f.want_key = false;
      if (scalar == nullptr) {
        Fail(mark, "a key that is not a plain value (a map key must be a name)");
        f.key.clear();
      } else {
        f.key = *scalar;
        if (!f.keys.insert(f.key).second) {
          Fail(mark, "field '" + f.prefix + f.key + "' is given twice");
        }
      }
      return "";
    }
    f.want_key = true;
    return f.prefix + f.key + ".";
  }

  void Fail(const YAML::Mark& mark, const std::string& what) {
    if (status_.ok()) {
      status_ = InvalidArgument(path_ + ":" + std::to_string(mark.line + 1) + ": " + what);
    }
  }

  std::string path_;
  Status status_;
  int documents_ = 0;
  std::vector<Frame> frames_;
};

}  // namespace

Status CheckYamlTree(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  TreeCheck check(path);
  // the first document, then one more call to see whether a second starts; never a loop: on
  // some malformed text (a lone ",") yaml-cpp reports a document on every call, consuming
  // nothing (found by tests/fuzz/yaml_config_fuzz)
  if (parser.HandleNextDocument(check)) (void)parser.HandleNextDocument(check);
  return check.status();
}

}  // namespace clrvis
