#include "core/config.h"

#include <algorithm>

#include "core/yaml_fields.h"

namespace clrvis {

const std::vector<std::string>& KnownEnvNames() {
  static const std::vector<std::string> names = {"reacher", "swimmer", "half_cheetah"};
  return names;
}

Status EnvConfig::Validate(const std::string& file) const {
  const auto& names = KnownEnvNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    return FieldError(file, "env.name",
                      "expected one of reacher, swimmer, half_cheetah, got '" + name + "'");
  }
  return Status::Ok();
}

Status RenderConfig::Validate(const std::string& file) const {
  if (width < 16 || width > 1024) {
    return FieldError(file, "render.width",
                      "expected 16..1024 pixels, got " + std::to_string(width));
  }
  if (height < 16 || height > 1024) {
    return FieldError(file, "render.height",
                      "expected 16..1024 pixels, got " + std::to_string(height));
  }
  return Status::Ok();
}

Status DdsConfig::Validate(const std::string& file) const {
  if (domain_id < 0 || domain_id > 232) {
    return FieldError(file, "dds.domain_id",
                      "expected 0..232, got " + std::to_string(domain_id));
  }
  if (profile.empty()) return FieldError(file, "dds.profile", "expected a profile name");
  return Status::Ok();
}

void ReadFields(YamlFields* f, EnvConfig* out) {
  f->Read("name", &out->name);
  f->Read("seed", &out->seed);
  f->Read("model_file", &out->model_file);
}

Status ActorsConfig::Validate(const std::string& file) const {
  if (count < 0 || count > 64) {
    return FieldError(file, "actors.count", "expected 0..64 actors, got " + std::to_string(count));
  }
  if (envs < 1 || envs > 256) {
    return FieldError(file, "actors.envs", "expected 1..256 envs, got " + std::to_string(envs));
  }
  if (max_chunk_steps < 1 || max_chunk_steps > 100000) {
    return FieldError(file, "actors.max_chunk_steps",
                      "expected 1..100000 steps, got " + std::to_string(max_chunk_steps));
  }
  return Status::Ok();
}

void ReadFields(YamlFields* f, ActorsConfig* out) {
  f->Read("count", &out->count);
  f->Read("envs", &out->envs);
  f->Read("max_chunk_steps", &out->max_chunk_steps);
}

void ReadFields(YamlFields* f, RenderConfig* out) {
  f->Read("width", &out->width);
  f->Read("height", &out->height);
}

void ReadFields(YamlFields* f, DdsConfig* out) {
  f->Read("domain_id", &out->domain_id);
  f->Read("profile_file", &out->profile_file);
  f->Read("profile", &out->profile);
}

}  // namespace clrvis
