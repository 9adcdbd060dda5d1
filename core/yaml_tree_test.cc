#include "core/yaml_tree.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/exceptions.h>

#include <fstream>

#include "core/yaml_fields.h"

namespace clrvis {
namespace {

std::string Check(const std::string& text) {
  const Status s = CheckYamlTree(text, "c.yaml");
  return s.ok() ? "ok" : s.message();
}

TEST(YamlTreeTest, AConfigShapedTreePasses) {
  EXPECT_EQ(Check("env:\n  name: reacher\n  seed: 0\nlist: [1, 2, {a: 1}]\nempty:\n"), "ok");
  EXPECT_EQ(Check("---\na: 1\n"), "ok");
  EXPECT_EQ(Check(""), "ok");
  // equal keys in different maps are not duplicates
  EXPECT_EQ(Check("a: {x: 1}\nb: {x: 2}\nc:\n  - {x: 1}\n  - {x: 2}\n"), "ok");
}

TEST(YamlTreeTest, AKeyGivenTwiceNamesItsLineAndField) {
  EXPECT_EQ(Check("a: 1\nb: 2\na: 3\n"), "c.yaml:3: field 'a' is given twice");
  EXPECT_EQ(Check("env:\n  name: x\n  seed: 1\n  name: y\n"),
            "c.yaml:4: field 'env.name' is given twice");
  EXPECT_EQ(Check("runs:\n  - {seed: 1, seed: 2}\n"), "c.yaml:2: field 'runs.seed' is given twice");
}

TEST(YamlTreeTest, KeysThatAreNotNamesAreRefused) {
  EXPECT_EQ(Check("a: 1\n? [x, y]\n: 2\n"),
            "c.yaml:2: a key that is not a plain value (a map key must be a name)");
  EXPECT_NE(Check("{b: 1}: 2\n").find("c.yaml:1: a key that is not a plain value"),
            std::string::npos);
  EXPECT_NE(Check("env:\n  ? \n  : 3\n").find("a key that is not a plain value"),
            std::string::npos);
}

TEST(YamlTreeTest, AnchorsAliasesAndSecondDocumentsAreRefused) {
  EXPECT_EQ(Check("a: &x 1\nb: 2\n"),
            "c.yaml:1: an anchor ('&name'): anchors and aliases are not supported here");
  // an alias needs its anchor first; one without is yaml-cpp's syntax error
  EXPECT_THROW(Check("a: 1\nb: *x\n"), YAML::ParserException);
  EXPECT_EQ(Check("a: 1\n---\nb: 2\n"), "c.yaml:2: more than one YAML document (a config is one)");
  // a lone comma makes yaml-cpp report documents for ever, consuming nothing: the check ends
  EXPECT_EQ(Check(","), "c.yaml:1: more than one YAML document (a config is one)");
  EXPECT_THROW(Check("a: 1\n,\n"), YAML::ParserException);
}

// "a billion laughs": ten levels of aliases, each ten of the level below, is 10^10 nodes to a
// walk of the graph; refused at its first anchor (this took minutes before the check)
TEST(YamlTreeTest, AnAliasBombIsRefusedAtItsFirstAnchor) {
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 10; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  EXPECT_EQ(Check(text),
            "c.yaml:1: an anchor ('&name'): anchors and aliases are not supported here");
}

// LoadYamlFile: every malformed file is an error naming the file and line, never an exception
TEST(YamlTreeTest, LoadYamlFileGivesErrorsNotExceptions) {
  const std::string path = "/tmp/clrvis_yaml_tree_test_" + std::to_string(getpid()) + ".yaml";
  const auto load = [&](const std::string& text) {
    std::ofstream(path) << text;
    auto root = LoadYamlFile(path);
    return root.ok() ? std::string("ok") : root.status().message();
  };
  EXPECT_EQ(load("a:\n  b: 1\n"), "ok");
  EXPECT_EQ(load("? {k: 1}\n: 2\n"),
            path + ":1: a key that is not a plain value (a map key must be a name)");
  EXPECT_NE(load("a: [1, 2\n").find(path + ":"), std::string::npos);
  EXPECT_NE(load("a: [1, 2\n").find("YAML syntax error"), std::string::npos);
  EXPECT_NE(load(std::string(20000, '[')).find("YAML syntax error"), std::string::npos);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace clrvis
