// LabelerConfig: the `labeler` section of a run config: which labeler (the paper's simulated
// CLRVis human, the DRLHP oracle baseline; the human web page comes later) and its settings.
#pragma once

#include <string>

#include "labeler/drlhp.h"
#include "labeler/simulated_human.h"

namespace clrvis {

struct DrlhpLabelerConfig {
  double seconds_per_comparison = 3.0;  // paper: the lower bound of Christiano et al.
  // "equal_time": each round gets floor(clrvis_seconds_per_round / 3) comparisons (the
  // paper's short-term figure); "schedule": `total` over `rounds` rounds, 25% first, then
  // hyperbolic (labeler/drlhp.h)
  std::string mode = "equal_time";
  double clrvis_seconds_per_round = 45.0;  // = simulated_human.seconds_per_ranking
  DrlhpScheduleConfig schedule;
  TeacherConfig teacher;
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, DrlhpLabelerConfig* out);

struct LabelerConfig {
  std::string kind = "simulated";  // simulated | drlhp
  SimulatedHumanConfig simulated_human;
  DrlhpLabelerConfig drlhp;
  double frame_timeout_s = 30.0;  // wait this long for the frames a map names, then go on
  Status Validate(const std::string& file) const;
};
void ReadFields(YamlFields* fields, LabelerConfig* out);

}  // namespace clrvis
