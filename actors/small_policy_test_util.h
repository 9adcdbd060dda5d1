// A small Reacher policy (one hidden layer of 8, every parameter 0.1) for the actors' tests.
#pragma once

#include <cstdint>
#include <string>

#include "core/nn/policy_snapshot.h"

namespace clrvis {

inline PolicySnapshot SmallReacherPolicy(uint64_t version, const std::string& env = "reacher") {
  PolicySnapshot s;
  s.version = version;
  s.env = env;
  s.obs_dim = 11;
  s.act_dim = 2;
  s.hidden = {8};
  s.normalize_obs = false;
  s.params.assign(static_cast<size_t>(s.ActorSpec().NumParams() + 2), 0.1f);
  return s;
}

}  // namespace clrvis
