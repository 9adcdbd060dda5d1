#include "deploy/experiment/map_tables.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "deploy/experiment/table_cells.h"

namespace clrvis::cli {
namespace {

// method -> seed -> round -> map
using MapsBySeed = std::map<ExperimentMethod, std::map<int, std::map<int, const MapRow*>>>;

MapsBySeed IndexMaps(const std::vector<MapRow>& rows) {
  MapsBySeed maps;
  for (const MapRow& m : rows) maps[m.method][m.seed][m.round] = &m;
  return maps;
}

int LastRound(const std::map<int, std::map<int, const MapRow*>>& seeds) {
  int last = -1;
  for (const auto& [seed, rounds] : seeds) last = std::max(last, rounds.rbegin()->first);
  return last;
}

// The seeds that have both a's round `a_round` and b's round `b_round`: their reward and gap.
void Pair(const std::map<int, std::map<int, const MapRow*>>& a, int a_round,
          const std::map<int, std::map<int, const MapRow*>>& b, int b_round, PairedValues* reward,
          PairedValues* gap) {
  for (const auto& [seed, rounds] : a) {
    const auto at = rounds.find(a_round);
    const auto other = b.find(seed);
    if (at == rounds.end() || other == b.end()) continue;
    const auto from = other->second.find(b_round);
    if (from == other->second.end()) continue;
    reward->at.push_back(at->second->mean_oracle_reward);
    reward->from.push_back(from->second->mean_oracle_reward);
    gap->at.push_back(at->second->gap_ratio);
    gap->from.push_back(from->second->gap_ratio);
  }
}

constexpr const char* kMapsExplained =
    "The states of each round's map (maps.csv): their mean oracle reward per state, and the gap "
    "ratio (the mean |oracle reward difference| between a state and its 10 nearest on the map "
    "over the mean over all pairs; 0: neighbours share their reward, about 1: no better than a "
    "random layout).";

}  // namespace

MapProgress ProgressAt(const ExperimentData& e, int round) {
  MapProgress p;
  const MapsBySeed maps = IndexMaps(e.maps);
  if (maps.size() != 1 || !(maps.begin()->first == ExperimentMethod::Clrvis())) return p;
  const auto& clrvis = maps.begin()->second;
  p.last = LastRound(clrvis);
  Pair(clrvis, round, clrvis, 0, &p.reward, &p.gap);
  return p;
}

// The folders whose only CLRVis method is full CLRVis (short-term, long-term): its maps at
// rounds 0, 4, 8 and the last, each seed's change from its round 0.
std::string ProgressionTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "| experiment | round | seeds | states' mean oracle reward | its change from round 0, "
       "paired [95%] | p (rises) | gap ratio | its change from round 0, paired [95%] | p "
       "(falls) |\n|---|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const ExperimentData& e : experiments) {
    const int last = ProgressAt(e, 0).last;
    if (last < 1) continue;
    for (int round : std::set<int>{0, 4, 8, last}) {
      if (round > last) continue;
      const MapProgress p = ProgressAt(e, round);
      const PairedValues &reward = p.reward, &gap = p.gap;
      if (reward.at.size() < 2) continue;
      any = true;
      r << "| " << e.name << " | " << round << " | " << reward.at.size() << " | ";
      if (round == 0) {
        r << MeanSeCell(reward.at, "%.3f") << " | - | - | " << MeanSeCell(gap.at, "%.3f")
          << " | - | - |\n";
      } else {
        r << PairedCells(reward, "%.3f", +1) << " | " << PairedCells(gap, "%.3f", -1) << " |\n";
      }
    }
  }
  return any ? "\n### The t-SNE progression: the maps CLRVis's labeler saw\n\n" +
                   std::string(kMapsExplained) + " Full CLRVis, seeds with both rounds.\n\n" +
                   r.str()
             : "";
}

// The folders with full CLRVis and variants of it (ablations, noise): each one's maps at full
// CLRVis's last round, against full CLRVis's, seed by seed.
std::string VariantMapsTable(const std::vector<ExperimentData>& experiments) {
  std::ostringstream r;
  r << "| experiment | method | round | seeds | states' mean oracle reward | - full CLRVis's, "
       "paired [95%] | gap ratio | - full CLRVis's, paired [95%] |\n"
       "|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const ExperimentData& e : experiments) {
    const MapsBySeed maps = IndexMaps(e.maps);
    const auto full = maps.find(ExperimentMethod::Clrvis());
    if (maps.size() < 2 || full == maps.end()) continue;
    const int last = LastRound(full->second);
    for (const auto& [method, seeds] : maps) {
      if (method == ExperimentMethod::Clrvis()) continue;
      PairedValues reward, gap;
      Pair(seeds, last, full->second, last, &reward, &gap);
      if (reward.at.size() < 2) continue;
      any = true;
      r << "| " << e.name << " | " << method.Name() << " | " << last << " | " << reward.at.size()
        << " | " << PairedCells(reward, "%.3f", 0) << " | " << PairedCells(gap, "%.3f", 0)
        << " |\n";
    }
  }
  return any ? "\n### The maps of CLRVis's variants\n\n" + std::string(kMapsExplained) +
                   " Each variant at full CLRVis's last round, seeds with both.\n\n" + r.str()
             : "";
}

}  // namespace clrvis::cli
