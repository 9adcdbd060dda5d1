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
