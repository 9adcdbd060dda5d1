// libFuzzer target for config text (core/yaml_tree.h, core/yaml_fields.h): any bytes are
// checked as a config's YAML, and if they pass, loaded and walked as the config loaders walk
// a run config (sections, typed fields, unknown-field checks). A crash, a sanitizer report, a
// timeout (an exponential walk) or an exception other than yaml-cpp's syntax error is a
// finding; an error Status is the expected answer.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/yaml_fields.h"
#include "core/yaml_tree.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    if (!clrvis::CheckYamlTree(text, "fuzz.yaml").ok()) return 0;
    const YAML::Node root = YAML::Load(text);
    clrvis::YamlFields top(root, "fuzz.yaml", "");
    clrvis::YamlFields env = top.Section("env");
    std::string name;
    uint64_t seed = 0;
    env.Read("name", &name);
    env.Read("seed", &seed);
    top.Merge(env.Finish());
    clrvis::YamlFields ppo = top.Section("ppo");
    int n_steps = 0;
    double lr = 0;
    bool norm = false;
    std::vector<int> hidden;
    std::vector<std::string> names;
    ppo.Read("n_steps", &n_steps);
    ppo.Read("learning_rate", &lr);
    ppo.Read("normalize", &norm);
    ppo.Read("hidden", &hidden);
    ppo.Read("names", &names);
    top.Merge(ppo.Finish());
    (void)top.Finish();
  } catch (const YAML::ParserException&) {
    // a syntax error: LoadYamlFile turns it into a Status naming the line
  }
  return 0;
}
