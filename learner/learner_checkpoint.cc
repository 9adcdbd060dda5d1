#include "learner/learner_checkpoint.h"

#include "core/binary_io.h"

namespace clrvis {
namespace {

constexpr uint64_t kMagic = 0x5450434b4e524c43ull;  // "CLRNKCPT"
constexpr uint64_t kFormat = 3;  // 2: no clock, no policy version; 3: the reward's members

}  // namespace

const char* LoopPhaseName(LoopPhase phase) {
  switch (phase) {
    case LoopPhase::kFeedback:
      return "feedback";
    case LoopPhase::kTraining:
      return "training";
    case LoopPhase::kDone:
      return "done";
  }
  return "?";
}

Status SaveLearnerCheckpoint(const std::string& path, const LearnerState& state) {
  const LoopPosition& p = *state.position;
  BinaryWriter w;
  w.U64(kMagic);
  w.U64(kFormat);
  state.ppo->SaveTo(&w);
  state.reward->SaveTo(&w);
  w.U64(static_cast<uint64_t>(p.phase));
  w.I64(p.round);
  w.I64(p.steps_in_phase);
  w.U64(p.reward_version);
  w.F64s(p.recent_returns.data(), p.recent_returns.size());
  for (const RewardAgreement* a : {&p.fit_agreement, &p.heldout_agreement}) {
    w.F64(a->all);
    w.F64(a->top_quarter);
  }
  w.U64(p.curve_rows);
  w.U64(p.metrics_rows);
  return w.CommitTo(path);
}

Status LoadLearnerCheckpoint(const std::string& path, int rounds, const LearnerState& state) {
  CLRVIS_ASSIGN_OR_RETURN(BinaryReader r, BinaryReader::FromFile(path));
  if (r.U64() != kMagic || r.U64() != kFormat) {
    return InvalidArgument("'" + path + "' is not a learner checkpoint of this version");
  }
  CLRVIS_RETURN_IF_ERROR(state.ppo->LoadFrom(&r, path));
  CLRVIS_RETURN_IF_ERROR(state.reward->LoadFrom(&r));
  LoopPosition p;
  const uint64_t phase = r.U64();
  const int64_t round = r.I64();
  p.steps_in_phase = r.I64();
  p.reward_version = r.U64();
  p.recent_returns = r.F64s();
  for (RewardAgreement* a : {&p.fit_agreement, &p.heldout_agreement}) {
    a->all = r.F64();
    a->top_quarter = r.F64();
  }
  p.curve_rows = r.U64();
  p.metrics_rows = r.U64();
  if (!r.status().ok()) return r.status();
  if (!r.at_end()) return InvalidArgument("'" + path + "' has trailing bytes");
  if (phase > static_cast<uint64_t>(LoopPhase::kDone) || round < 0 || round >= rounds) {
    return InvalidArgument("'" + path + "' is at round " + std::to_string(round) +
                           " of a run with " + std::to_string(rounds));
  }
  p.phase = static_cast<LoopPhase>(phase);
  p.round = static_cast<int>(round);
  *state.position = p;
  return Status::Ok();
}

}  // namespace clrvis
