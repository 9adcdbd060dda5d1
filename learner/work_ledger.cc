#include "learner/work_ledger.h"

#include <algorithm>
#include <set>

namespace clrvis {
namespace {

// the mean interval follows the last few deliveries (an exponential mean of weight 1/8 once
// eight are measured), so a holder that slows down is given longer soon
constexpr int kIntervalMemory = 8;

}  // namespace

void WorkLedger::Clear() {
  units_.clear();
  for (auto& [id, h] : holders_) {
    h.clock_s = 0;
    h.last_move_s = -1;
  }
}

void WorkLedger::Deal(uint32_t unit, const std::string& actor, double now_s) {
  const bool was_busy = !UnitsOf(actor).empty();
  Unit& u = units_[unit];
  u.holder = actor;
  u.finished = false;
  ++u.deals;
  u.offered.insert(actor);
  Holder& h = holders_[actor];
  h.clock_s = now_s;
  if (!was_busy) h.last_move_s = -1;  // the time it held nothing is no interval of its work
}

void WorkLedger::Offer(uint32_t unit, const std::string& actor) {
  const auto u = units_.find(unit);
  if (u != units_.end()) u->second.offered.insert(actor);
}

bool WorkLedger::WasOffered(uint32_t unit, const std::string& actor) const {
  const auto u = units_.find(unit);
  return u != units_.end() && u->second.offered.count(actor) != 0;
}

void WorkLedger::Moved(uint32_t unit, double now_s) {
  const auto u = units_.find(unit);
  if (u == units_.end() || u->second.holder.empty()) return;
  Holder& h = holders_[u->second.holder];
  if (h.last_move_s >= 0 && now_s - h.last_move_s >= kBurstSeconds) {
    const double interval = now_s - h.last_move_s;
    h.intervals = std::min(h.intervals + 1, kIntervalMemory);
    h.mean_interval_s += (interval - h.mean_interval_s) / h.intervals;
  }
  h.last_move_s = now_s;
  h.clock_s = now_s;
}

void WorkLedger::Finished(uint32_t unit) {
  const auto u = units_.find(unit);
  if (u != units_.end()) u->second.finished = true;
}

const std::string& WorkLedger::HolderOf(uint32_t unit) const {
  static const std::string kNone;
  const auto u = units_.find(unit);
  return u == units_.end() ? kNone : u->second.holder;
}

bool WorkLedger::finished(uint32_t unit) const {
  const auto u = units_.find(unit);
  return u != units_.end() && u->second.finished;
}

std::vector<uint32_t> WorkLedger::UnitsOf(const std::string& actor) const {
  std::vector<uint32_t> out;
  for (const auto& [id, u] : units_) {
    if (u.holder == actor && !u.finished) out.push_back(id);
  }
  return out;
}

double WorkLedger::DeadlineOf(const std::string& actor) const {
  const auto it = holders_.find(actor);
  if (it == holders_.end()) return deadlines_.first_factor * deadlines_.min_deadline_s;
  const Holder& h = it->second;
  const double base =
      h.intervals == 0 ? deadlines_.min_deadline_s
                       : std::max(deadlines_.min_deadline_s, deadlines_.factor * h.mean_interval_s);
  // nothing delivered since it was dealt work while idle: its first delivery of the deal
  return h.last_move_s < 0 ? deadlines_.first_factor * base : base;
}

double WorkLedger::IdleOf(const std::string& actor, double now_s) const {
  const auto h = holders_.find(actor);
  if (h == holders_.end() || UnitsOf(actor).empty()) return 0;
  return now_s - h->second.clock_s;
}

std::vector<std::string> WorkLedger::Overdue(double now_s) const {
  std::set<std::string> busy;  // one pass over the units, however many holders there are
  for (const auto& [id, u] : units_) {
    if (!u.finished && !u.holder.empty()) busy.insert(u.holder);
  }
  std::vector<std::string> out;
  for (const std::string& id : busy) {
    if (now_s - holders_.at(id).clock_s > DeadlineOf(id)) out.push_back(id);
  }
  return out;
}

int WorkLedger::Deals(uint32_t unit) const {
  const auto u = units_.find(unit);
  return u == units_.end() ? 0 : u->second.deals;
}

std::string WorkLedger::PickFor(uint32_t unit, const std::string& holder,
                                const std::vector<std::string>& candidates) const {
  std::vector<std::string> others;
  for (const std::string& c : candidates) {
    if (c != holder) others.push_back(c);
  }
  if (others.empty()) {
    return std::find(candidates.begin(), candidates.end(), holder) != candidates.end() ? holder
                                                                                       : "";
  }
  const size_t turn = static_cast<size_t>(unit) + static_cast<size_t>(Deals(unit));
  return others[turn % others.size()];
}

}  // namespace clrvis
