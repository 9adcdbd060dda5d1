#include "core/state_observations.h"

#include <cmath>
#include <limits>

namespace clrvis {

StatusOr<nlohmann::json> ObservationsJson(const std::vector<uint64_t>& ids,
                                          const StateObservations& states) {
  nlohmann::json out = nlohmann::json::array();
  for (uint64_t id : ids) {
    const auto it = states.find(id);
    if (it == states.end() || it->second.empty()) {
      return InvalidArgument("state " + std::to_string(id) + " has no observation to log");
    }
    out.push_back(nlohmann::json::array({id, it->second}));
  }
  return out;
}

StatusOr<StateObservations> ParseObservations(const nlohmann::json& j, const std::string& where) {
  const std::string expected = where + ": states must be [[state id, [numbers]], ...]";
  if (!j.is_array()) return InvalidArgument(expected);
  StateObservations out;
  size_t dim = 0;
  for (const nlohmann::json& entry : j) {
    if (!entry.is_array() || entry.size() != 2 || !entry[0].is_number_unsigned() ||
        !entry[1].is_array() || entry[1].empty()) {
      return InvalidArgument(expected);
    }
    std::vector<float> state;
    for (const nlohmann::json& x : entry[1]) {
      if (!x.is_number() || !std::isfinite(x.get<double>()) ||
          std::abs(x.get<double>()) > std::numeric_limits<float>::max()) {
        return InvalidArgument(where + ": a state holds a value that is not a finite number");
      }
      state.push_back(static_cast<float>(x.get<double>()));
    }
    if (dim != 0 && state.size() != dim) {
      return InvalidArgument(where + ": the states are not all of one size");
    }
    dim = state.size();
    if (!out.emplace(entry[0].get<uint64_t>(), std::move(state)).second) {
      return InvalidArgument(where + ": state " + entry[0].dump() + " is given twice");
    }
  }
  return out;
}

}  // namespace clrvis
