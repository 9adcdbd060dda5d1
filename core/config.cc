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

Status RunConfig::Validate() const {
  CLRVIS_RETURN_IF_ERROR(env.Validate(file));
  CLRVIS_RETURN_IF_ERROR(render.Validate(file));
  CLRVIS_RETURN_IF_ERROR(dds.Validate(file));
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

namespace {
template <typename T>
void ReadSection(YamlFields* top, const char* key, T* out) {
  YamlFields section = top->Section(key);
  ReadFields(&section, out);
  top->Merge(section.Finish());
}
}  // namespace

StatusOr<RunConfig> LoadRunConfig(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(YAML::Node root, LoadYamlFile(path));
  RunConfig config;
  config.file = path;
  YamlFields top(root, path, "");
  ReadSection(&top, "env", &config.env);
  ReadSection(&top, "render", &config.render);
  ReadSection(&top, "dds", &config.dds);
  CLRVIS_RETURN_IF_ERROR(top.Finish());
  CLRVIS_RETURN_IF_ERROR(config.Validate());
  return config;
}

}  // namespace clrvis
