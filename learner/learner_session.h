// The learner's sessions of a run (RUN/learner.session): a run stopped and resumed has several.
// A session's number (1, 2, ...) is the top half of every policy version and sample request
// number it publishes, so that they are newer than anything an earlier session published
// (actors refuse older ones) while the checkpoint, which holds only what the run computed,
// keeps no count of publications. The file also keeps the wall seconds of the run so far, for
// the wall-clock logs. Text ("session N", "wall_s S"), replaced atomically and durably at the
// start of a session and at each checkpoint; a file that does not parse is refused naming it.
#pragma once

#include <cstdint>
#include <string>

#include "core/status.h"

namespace clrvis {

struct LearnerSession {
  uint64_t number = 1;
  double wall_before_s = 0;  // wall seconds of the run's earlier sessions

  // The n-th publication of this session (n >= 1) as a version or request number.
  uint64_t Tag(uint64_t n) const { return (number << 32) | n; }
};

// The next session of the run whose file is `path` (the first if there is none), recorded.
StatusOr<LearnerSession> BeginLearnerSession(const std::string& path);
// Records that the run has taken `wall_s` wall seconds so far.
Status RecordLearnerWall(const std::string& path, const LearnerSession& session, double wall_s);

}  // namespace clrvis
