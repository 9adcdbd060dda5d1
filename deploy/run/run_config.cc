#include "deploy/run/run_config.h"

#include "core/files.h"
#include "core/yaml_fields.h"
#include "deploy/shipped_files.h"

namespace clrvis {

Status RunConfig::Validate() const {
  CLRVIS_RETURN_IF_ERROR(env.Validate(file));
  CLRVIS_RETURN_IF_ERROR(render.Validate(file));
  CLRVIS_RETURN_IF_ERROR(dds.Validate(file));
  CLRVIS_RETURN_IF_ERROR(security.Validate(file));
  CLRVIS_RETURN_IF_ERROR(actors.Validate(file));
  CLRVIS_RETURN_IF_ERROR(learner.Validate(file));
  CLRVIS_RETURN_IF_ERROR(ppo.Validate(file));
  CLRVIS_RETURN_IF_ERROR(reward_model.Validate(file));
  CLRVIS_RETURN_IF_ERROR(embedder.Validate(file));
  CLRVIS_RETURN_IF_ERROR(labeler.Validate(file));
  const DrlhpScheduleConfig& schedule = labeler.drlhp.schedule;
  if (labeler.kind == LabelerKind::kDrlhp && labeler.drlhp.mode == DrlhpMode::kSchedule &&
      schedule.rounds + 1 < learner.rounds) {
    // rounds past the schedule would get no comparisons and the learner would wait for them
    return FieldError(file, "labeler.drlhp.schedule.rounds",
                      "at least learner.rounds - 1 = " + std::to_string(learner.rounds - 1) +
                          ", got " + std::to_string(schedule.rounds));
  }
  if (labeler.compares() && labeler.drlhp.query_selection == QuerySelection::kDisagreement &&
      reward_model.ensemble < 2) {
    // the members' disagreement picks the queries: one model has none
    return FieldError(file, "reward_model.ensemble",
                      "2 or more members for labeler.drlhp.query_selection: disagreement, got " +
                          std::to_string(reward_model.ensemble));
  }
  return Status::Ok();
}

namespace {

// `path`: the file it came from (relative paths in it are relative to its folder).
StatusOr<RunConfig> ParseRunConfig(const YAML::Node& root, const std::string& path) {
  RunConfig config;
  config.file = path;
  YamlFields top(root, path, "");
  ReadSection(&top, "env", &config.env);
  ReadSection(&top, "render", &config.render);
  ReadSection(&top, "dds", &config.dds);
  ReadSection(&top, "security", &config.security);
  ReadSection(&top, "actors", &config.actors);
  ReadSection(&top, "learner", &config.learner);
  ReadSection(&top, "ppo", &config.ppo);
  ReadSection(&top, "reward_model", &config.reward_model);
  ReadSection(&top, "embedder", &config.embedder);
  ReadSection(&top, "labeler", &config.labeler);
  CLRVIS_RETURN_IF_ERROR(top.Finish());
  std::string& keystore = config.security.keystore;
  if (!keystore.empty() && keystore.front() != '/') {  // relative to the config's folder
    keystore = Absolute(ParentFolder(path) + "/" + keystore);
  }
  CLRVIS_RETURN_IF_ERROR(config.Validate());
  return config;
}

}  // namespace

StatusOr<RunConfig> LoadRunConfig(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(YAML::Node root, LoadYamlFile(path));
  return ParseRunConfig(root, path);
}

const char* ShippedConfigText(const std::string& env_name) {
  return ShippedFile("configs/" + env_name + ".yaml");
}

StatusOr<RunConfig> LoadShippedConfig(const std::string& env_name) {
  const char* text = ShippedConfigText(env_name);
  if (text == nullptr) {
    return NotFound("no shipped config for environment '" + env_name +
                    "' (reacher, swimmer, half_cheetah)");
  }
  const std::string what = "the shipped " + env_name + ".yaml";
  CLRVIS_ASSIGN_OR_RETURN(YAML::Node root, LoadYamlText(text, what));
  return ParseRunConfig(root, what);
}

}  // namespace clrvis
