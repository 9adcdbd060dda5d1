// CheckYamlTree: the shape every YAML file this project reads must have, checked on the
// parser's events before yaml-cpp builds a node graph, in time linear in the text: one
// document; map keys that are plain scalars, each once in its map; no anchors or aliases (an
// alias makes the graph a DAG whose walk is exponential, and a config has no need of one).
// The error names the file and line. yaml-cpp's own depth guard bounds the nesting.
#pragma once

#include <string>

#include "core/status.h"

namespace clrvis {

// `path` is what the error calls the text. A YAML syntax error is thrown as yaml-cpp's
// YAML::ParserException, as YAML::Load would.
Status CheckYamlTree(const std::string& text, const std::string& path);

}  // namespace clrvis
