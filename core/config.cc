#include "core/config.h"

#include <arpa/inet.h>

#include <algorithm>
#include <cstdlib>

#include "core/task_spec.h"
#include "core/yaml_fields.h"

namespace clrvis {

Status ParseHostPort(const std::string& text, std::string* address, int* port) {
  const size_t colon = text.find(':');
  *address = text.substr(0, colon);
  *port = 0;
  in_addr parsed{};
  if (::inet_pton(AF_INET, address->c_str(), &parsed) != 1) {
    return InvalidArgument("'" + text + "' is not an IPv4 address (a.b.c.d or a.b.c.d:port)");
  }
  if (colon != std::string::npos) {
    const std::string p = text.substr(colon + 1);
    char* end = nullptr;
    const long value = std::strtol(p.c_str(), &end, 10);
    if (p.empty() || *end != '\0' || value < 1 || value > 65535) {
      return InvalidArgument("'" + text + "' has no valid port after the colon");
    }
    *port = static_cast<int>(value);
  }
  return Status::Ok();
}

Status EnvConfig::Validate(const std::string& file) const {
  if (!FindTask(name).ok()) {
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
  if (!(discovery_deadline_s >= 0 && discovery_deadline_s <= 86400)) {
    return FieldError(file, "dds.discovery_deadline_s", "seconds 0..86400 (0: wait for ever)");
  }
  if (domain_id < 0 || domain_id > 232) {
    return FieldError(file, "dds.domain_id", "expected 0..232, got " + std::to_string(domain_id));
  }
  if (profile.empty()) return FieldError(file, "dds.profile", "expected a profile name");
  std::string address;
  int port = 0;
  for (const std::string& peer : peers) {
    if (Status s = ParseHostPort(peer, &address, &port); !s.ok()) {
      return FieldError(file, "dds.peers", s.message());
    }
  }
  if (!discovery_server.empty()) {
    if (Status s = ParseHostPort(discovery_server, &address, &port); !s.ok()) {
      return FieldError(file, "dds.discovery_server", s.message());
    }
  }
  return Status::Ok();
}

Status SecurityConfig::Validate(const std::string& file) const {
  if (!keystore.empty() && keystore.front() != '/') {
    return FieldError(file, "security.keystore",
                      "an absolute path after loading, got '" + keystore + "'");
  }
  return Status::Ok();
}

void ReadFields(YamlFields* f, EnvConfig* out) {
  f->Read("name", &out->name);
  f->Read("seed", &out->seed);
  f->Read("model_file", &out->model_file);
}

Status ActorsConfig::Validate(const std::string& file) const {
  if (count < 1 || count > 64) {
    return FieldError(file, "actors.count", "expected 1..64 actors, got " + std::to_string(count));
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
  f->Read("discovery_deadline_s", &out->discovery_deadline_s);
  f->Read("profile_file", &out->profile_file);
  f->Read("profile", &out->profile);
  f->Read("peers", &out->peers);
  f->Read("discovery_server", &out->discovery_server);
}

void ReadFields(YamlFields* f, SecurityConfig* out) { f->Read("keystore", &out->keystore); }

}  // namespace clrvis
