#include "learner/learner_session.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/files.h"

namespace clrvis {
namespace {

Status Write(const std::string& path, uint64_t number, double wall_s) {
  char text[96];
  std::snprintf(text, sizeof(text), "session %llu\nwall_s %.3f\n",
                static_cast<unsigned long long>(number), wall_s);
  return ReplaceFile(path, std::string(text));
}

}  // namespace

StatusOr<LearnerSession> BeginLearnerSession(const std::string& path) {
  LearnerSession s;
  s.number = 0;
  if (PathExists(path)) {
    std::ifstream in(path);
    std::string session_key, wall_key;
    double wall = 0;
    uint64_t number = 0;
    if (!(in >> session_key >> number >> wall_key >> wall) || session_key != "session" ||
        wall_key != "wall_s" || number == 0 || number >= (uint64_t{1} << 31) ||
        !std::isfinite(wall) || wall < 0) {
      return InvalidArgument("'" + path +
                             "' is not a learner session file (expected 'session N' and "
                             "'wall_s SECONDS')");
    }
    s.number = number;
    s.wall_before_s = wall;
  }
  ++s.number;
  CLRVIS_RETURN_IF_ERROR(Write(path, s.number, s.wall_before_s));
  return s;
}

Status RecordLearnerWall(const std::string& path, const LearnerSession& session, double wall_s) {
  return Write(path, session.number, wall_s);
}

}  // namespace clrvis
