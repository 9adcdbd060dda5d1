// LearnerCounters: what the learner counted of its inputs and its work in this session (the
// dropped samples by kind, the work dealt again, the reward fits); its status reports them
// (learner/clrvis_loop_report.cc) and the feedback round adds to them (learner/feedback_round.h).
#pragma once

#include <cstdint>

namespace clrvis {

struct LearnerCounters {
  uint64_t chunks = 0, stale_chunks = 0, malformed_chunks = 0;
  uint64_t frames = 0, stale_frames = 0, malformed_frames = 0;
  // chunks and frames of a slot never given to the actor that says it made them
  uint64_t undealt_work = 0;
  // statuses, chunks and frames of an actor id sent under another certificate than the one
  // that announced it (core/actor_identities.h)
  uint64_t impersonations = 0;
  uint64_t stale_feedback = 0, malformed_feedback = 0;
  uint64_t republished = 0;      // rollouts dealt again after a stall
  uint64_t sample_requests = 0;  // in this session, re-asks included
  uint64_t asked_actors = 0;     // the actors the round's last request asked
  uint64_t lost_actors = 0;      // asked actors that went quiet before sending their share
  uint64_t overdue_actors = 0;   // live holders of slots that sat on them past their deadline
  uint64_t reasked_states = 0;   // the states they owed, asked of the others
  uint64_t reasked_rounds = 0;   // rounds asked again whole: their feedback was late
  uint64_t reward_fits = 0;      // in this session
};

}  // namespace clrvis
