// StateObservations: the observation of each state a person labelled, as the logs of the
// labeling pages keep them (core/ranking_log.h, core/comparison_log.h), so a record is
// self-contained: a label the learner never acknowledged is restored on resume with exactly the
// states it labels, whatever the actors sample again. In JSON: [[state id, [x, ...]], ...]
// (floats as doubles: JSON's shortest text of a double reads back to the same float).
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

// state id -> its observation (obs_dim floats)
using StateObservations = std::map<uint64_t, std::vector<float>>;

// [[id, [x, ...]], ...] of `ids` in their order; an id without an observation is an error.
StatusOr<nlohmann::json> ObservationsJson(const std::vector<uint64_t>& ids,
                                          const StateObservations& states);
// The observations of [[id, [x, ...]], ...]: finite floats, all of one size, no id twice;
// `where` ("file:line") begins every error.
StatusOr<StateObservations> ParseObservations(const nlohmann::json& j, const std::string& where);

}  // namespace clrvis
