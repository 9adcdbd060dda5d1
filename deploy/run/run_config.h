// RunConfig: the whole YAML file of a run (deploy/configs/ENV.yaml), one section per
// component, each a typed struct with the documented defaults and a Validate().
// Loading rejects unknown fields and names file, line and field in every error.
#pragma once

#include <string>

#include "core/config.h"
#include "embedder/embedder_config.h"
#include "labeler/labeler_config.h"
#include "learner/learner_config.h"
#include "learner/ppo_config.h"
#include "learner/reward_model.h"

namespace clrvis {

struct RunConfig {
  std::string file;  // where it was loaded from, for messages
  EnvConfig env;
  RenderConfig render;
  DdsConfig dds;
  SecurityConfig security;
  ActorsConfig actors;
  LearnerConfig learner;
  PpoConfig ppo;
  RewardModelConfig reward_model;
  EmbedderConfig embedder;
  LabelerConfig labeler;
  Status Validate() const;
};

StatusOr<RunConfig> LoadRunConfig(const std::string& path);

// The shipped config of an environment (deploy/configs/ENV.yaml, compiled in; installed as
// share/clrvis/configs/ENV.yaml): its text (nullptr for an unknown env), and loaded.
const char* ShippedConfigText(const std::string& env_name);
StatusOr<RunConfig> LoadShippedConfig(const std::string& env_name);

}  // namespace clrvis
