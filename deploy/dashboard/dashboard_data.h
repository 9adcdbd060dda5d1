// What the dashboard (deploy/dashboard/dashboard_server.h) shows of a run, as one JSON document
// built from the run's own files each time it is asked (they are the run's record; nothing is kept
// twice) and the nodes' statuses:
//   run      env, labeler kind, rounds
//   curve    the learner's RUN/curve.csv: env steps and oracle return per PPO update
//   rounds   RUN/metrics.csv: per feedback round its human seconds, env steps, oracle return,
//            and the reward model's agreement (on the round's states; on held-out states)
//   oracle   an oracle PPO run's curve.csv (`clrvis oracle`), when one is given: its curve and
//            its final return (the mean of its last 10 updates), the line of the figures
//   map      the latest RUN/maps/round_NNN.csv: x, y, learned and (for the simulated
//            labelers: a person labelling must not see it) oracle reward of each state
//   nodes    the NodeTable (deploy/run/node_table.h)
// Long curves are thinned to at most kMaxPoints (the last point kept); missing files give
// empty arrays; a value that is not a number (nan) is null. Files are read up to kMaxFileBytes.
#pragma once

#include <string>

#include "deploy/run/node_table.h"

namespace clrvis::cli {

struct DashboardSources {
  std::string run_dir;
  std::string env, labeler;
  int rounds = 0;
  std::string oracle_dir;  // "" for none
};

inline constexpr size_t kMaxPoints = 2000;
inline constexpr size_t kMaxFileBytes = 64u << 20;

std::string DashboardJson(const DashboardSources& sources, const NodeTable& nodes,
                          NodeTable::Clock::time_point now);

}  // namespace clrvis::cli
