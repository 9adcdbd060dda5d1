// WorkLedger: who holds which units of the learner's work (the rollout slots of a policy, the
// sample slots of a round) and whether each holder keeps up. Liveness by progress, not by
// heartbeat: an actor whose status comes every second but whose work never does is found here.
//
// A holder's clock starts when it is dealt a unit and restarts whenever one of its units moves
// (a chunk or a frame of it arrives). A holder with an unfinished unit whose clock passes its
// deadline is overdue: the caller deals its units to another actor (PickFor) and holds it
// suspect (learner/actor_roster.h). The deadline is `factor` times the holder's expected time
// between two deliveries (measured: the mean of its recent intervals, arrivals closer than
// kBurstSeconds counting as one), never less than `min_deadline_s` (the deadline before any
// interval is measured); first_factor times that for a holder's first delivery after it was
// dealt work while it held none (its environments start, its frame readers match).
// Measured intervals outlive Clear(), so the next round starts from the rates seen.
//
// What the ledger says decides who does the work, never what it computes: units are logical
// ids whose results do not depend on who made them (core/rollout_slot.h, core/sampling.h).
// Plain values, time passed in; not thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace clrvis {

struct WorkDeadlines {
  double min_deadline_s = 5.0;  // learner.progress_deadline_s
  double factor = 4.0;          // "a few times the expected time of a unit"
  double first_factor = 2.0;    // a holder's first delivery of a deal: first_factor x the deadline
};

class WorkLedger {
 public:
  // arrivals closer together than this are one delivery (a chunk burst, an episode's frames)
  static constexpr double kBurstSeconds = 0.05;

  explicit WorkLedger(WorkDeadlines deadlines = {}) : deadlines_(deadlines) {}

  // Forgets every holding (a new round, a new policy); the measured rates stay.
  void Clear();
  // `unit` is `actor`'s from `now_s`; the actor's clock restarts.
  void Deal(uint32_t unit, const std::string& actor, double now_s);
  // `actor` was given a copy of `unit` (its holder stays who it was).
  void Offer(uint32_t unit, const std::string& actor);
  // Whether `unit` was dealt to `actor`, or a copy of it given, since the last Clear(): work of
  // it from any other actor is not the learner's to take.
  bool WasOffered(uint32_t unit, const std::string& actor) const;
  // Work of `unit` arrived at `now_s`: its holder's clock restarts, the interval is measured.
  void Moved(uint32_t unit, double now_s);
  // `unit` needs nothing more: it no longer keeps its holder on the clock.
  void Finished(uint32_t unit);

  // "" if `unit` was not dealt
  const std::string& HolderOf(uint32_t unit) const;
  bool finished(uint32_t unit) const;
  // The unfinished units of `actor`, in unit order.
  std::vector<uint32_t> UnitsOf(const std::string& actor) const;
  // Holders of an unfinished unit whose clock passed their deadline at `now_s`, in id order.
  std::vector<std::string> Overdue(double now_s) const;
  // How long `actor` may go without delivering before it is overdue.
  double DeadlineOf(const std::string& actor) const;
  // Seconds since `actor`'s clock last started (0 if it holds nothing).
  double IdleOf(const std::string& actor, double now_s) const;
  // How many times `unit` was dealt since the last Clear().
  int Deals(uint32_t unit) const;

  // Who takes `unit` away from `holder`: one of `candidates` (in id order) other than the
  // holder, rotating with the unit and how often it was dealt, so no unit goes straight back to
  // the actor that sat on it and repeated stalls try every other actor; the holder itself only
  // if it is the only candidate. "" if there are no candidates.
  std::string PickFor(uint32_t unit, const std::string& holder,
                      const std::vector<std::string>& candidates) const;

 private:
  struct Unit {
    std::string holder;
    bool finished = false;
    int deals = 0;
    std::set<std::string> offered;  // every actor dealt it or given a copy
  };
  struct Holder {
    double clock_s = 0;       // when its clock last started
    double last_move_s = -1;  // its last delivery (-1: none since its clock started by a deal)
    double mean_interval_s = 0;
    int intervals = 0;  // measured so far (the mean is of the last few: see Moved)
  };
  WorkDeadlines deadlines_;
  std::map<uint32_t, Unit> units_;
  std::map<std::string, Holder> holders_;
};

}  // namespace clrvis
