#include "deploy/cli/human_time_rounds.h"

#include <cstdio>

#include "core/dds/captured_rounds.h"

namespace clrvis::cli {

// The rounds of a capture whose map's every state has its frame, in round order.
StatusOr<std::vector<CapturedRound>> ReadRounds(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(const dds::CapturedRun run, dds::ReadCapturedRun(path));
  std::vector<CapturedRound> rounds;
  for (const auto& [round, captured] : run.rounds) {
    if (!captured.map) continue;
    const msg::StateMap& map = *captured.map;
    if (map.xy().size() != 2 * map.state_ids().size()) {
      return InvalidArgument(path + ": a StateMap of round " + std::to_string(round) +
                             " whose xy is not two numbers per state");
    }
    CapturedRound r;
    r.round = round;
    const auto& have = captured.frames;
    for (size_t i = 0; i < map.state_ids().size(); ++i) {
      auto f = have.find(map.state_ids()[i]);
      if (f == have.end()) break;
      MapPoint p;
      p.state_id = map.state_ids()[i];
      p.x = map.xy()[2 * i];
      p.y = map.xy()[2 * i + 1];
      p.oracle_reward = f->second.oracle_reward();
      r.points.push_back(p);
      r.states.push_back({std::to_string(p.state_id), map.xy()[2 * i], map.xy()[2 * i + 1],
                          f->second.image_png(), f->second.state()});
    }
    if (r.points.size() != map.state_ids().size()) {
      std::fprintf(stderr, "human-time: %s: round %u's map names states without frames: skipped\n",
                   path.c_str(), round);
      continue;
    }
    rounds.push_back(std::move(r));
  }
  if (rounds.empty()) return InvalidArgument(path + ": no round with its map and frames");
  return rounds;
}

}  // namespace clrvis::cli
