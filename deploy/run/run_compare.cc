#include "deploy/run/run_compare.h"

#include <dirent.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "core/files.h"

namespace clrvis::cli {
namespace {

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool IsText(const std::string& file) {
  return file.size() > 4 && file.compare(file.size() - 4, 4, ".csv") == 0;
}

std::string Hex(const std::string& bytes, size_t at) {
  std::string out;
  char h[4];
  for (size_t i = at; i < bytes.size() && i < at + 16; ++i) {
    std::snprintf(h, sizeof(h), "%02x", static_cast<unsigned char>(bytes[i]));
    out += h;
  }
  return out.empty() ? "(end of file)" : out;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::optional<RunDifference> CompareFile(const std::string& file, const std::string& a,
                                         const std::string& b) {
  if (a == b) return std::nullopt;
  RunDifference d;
  d.file = file;
  if (IsText(file)) {
    const std::vector<std::string> la = Lines(a), lb = Lines(b);
    size_t k = 0;
    while (k < la.size() && k < lb.size() && la[k] == lb[k]) ++k;
    d.where = "line " + std::to_string(k + 1);
    d.a = k < la.size() ? la[k] : "(end of file)";
    d.b = k < lb.size() ? lb[k] : "(end of file)";
    return d;
  }
  size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
  d.where = "byte " + std::to_string(k) + " (of " + std::to_string(a.size()) + " and " +
            std::to_string(b.size()) + ")";
  d.a = Hex(a, k);
  d.b = Hex(b, k);
  return d;
}

}  // namespace

std::vector<std::string> ComputedFiles(const std::string& dir) {
  std::vector<std::string> files;
  for (const char* f :
       {"curve.csv", "metrics.csv", "comparisons.log", "learner.ckpt", "embedder.ckpt"}) {
    if (PathExists(dir + "/" + f)) files.push_back(f);
  }
  std::vector<std::string> maps;
  if (DIR* d = opendir((dir + "/maps").c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.rfind("round_", 0) == 0 && IsText(name)) maps.push_back("maps/" + name);
    }
    closedir(d);
  }
  std::sort(maps.begin(), maps.end());
  files.insert(files.end(), maps.begin(), maps.end());
  return files;
}

std::string RunDifference::Describe() const {
  return file + ", " + where + ":\n  A: " + a + "\n  B: " + b;
}

std::optional<RunDifference> FirstDifference(const std::string& a, const std::string& b,
                                             std::vector<std::string>* compared) {
  const std::vector<std::string> fa = ComputedFiles(a), fb = ComputedFiles(b);
  std::vector<std::string> all = fa;
  for (const std::string& f : fb) {
    if (std::find(all.begin(), all.end(), f) == all.end()) all.push_back(f);
  }
  if (compared != nullptr) *compared = all;
  const std::set<std::string> in_a(fa.begin(), fa.end()), in_b(fb.begin(), fb.end());
  for (const std::string& f : all) {
    if (in_a.count(f) == 0 || in_b.count(f) == 0) {
      return RunDifference{f, in_a.count(f) ? "only in A" : "only in B", "", ""};
    }
    if (auto d = CompareFile(f, Read(a + "/" + f), Read(b + "/" + f))) return d;
  }
  return std::nullopt;
}

}  // namespace clrvis::cli
