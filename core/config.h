// Typed configuration of the components every node shares (environment, rendering, DDS),
// read from YAML (rl-baselines3-zoo style: one file per environment under deploy/configs/,
// one mapping per component; the whole file is deploy/run/run_config.h).
//
// Each struct holds the documented default of every field (the paper's values where it gives
// them) and a Validate() that says what is wrong, naming the file and the dotted field.
// Loading rejects unknown fields, so a misspelt key is an error rather than a silent default.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis {

class YamlFields;

// "a.b.c.d" or "a.b.c.d:port" -> address and port (0 if none given); an error names the text.
Status ParseHostPort(const std::string& text, std::string* address, int* port);

struct EnvConfig {
  std::string name = "reacher";  // reacher | swimmer | half_cheetah
  uint64_t seed = 0;             // seeds reset noise; every actor derives its own from it
  std::string model_file;        // empty: the MJCF model built into the binary
  Status Validate(const std::string& file) const;
};

struct RenderConfig {
  int width = 100;  // the paper renders and resizes to 100x100
  int height = 100;
  Status Validate(const std::string& file) const;
};

struct DdsConfig {
  int domain_id = 0;         // 0..232 (RTPS port mapping limit)
  std::string profile_file;  // empty: $CLRVIS_DDS_PROFILE, else the built-in profile
  std::string profile = "clrvis_participant";
  // actors across hosts (docs/running.md, "Actors across hosts"): unicast peers ("a.b.c.d[:port]")
  // or a discovery server ("a.b.c.d:port"); empty: multicast discovery only
  std::vector<std::string> peers;
  std::string discovery_server;
  // a node that has not met every role it works with (an endpoint matched with one of each;
  // with DDS Security, after their handshake) this long after its participant was made starts
  // again with a new participant (core/dds/peer_watch.h); 0: it waits for ever. Nodes that
  // meet do so in 2-7 s here (16 actors over 4 hosts, bench/RESULTS.md "Scale"), but a secure
  // handshake between nodes started at once stalls for good often enough that every secure
  // spread run of the scale bench met one: this deadline is what it costs
  double discovery_deadline_s = 20;
  Status Validate(const std::string& file) const;
};

// DDS Security of every participant of a run (core/dds/security.h). Empty keystore: none; a
// one-host run then keeps its UDP on loopback, and a run across hosts needs --insecure.
struct SecurityConfig {
  // the folder `clrvis security init` made; relative to the config file's folder
  std::string keystore;
  Status Validate(const std::string& file) const;
};

// The rollout actors of a run: how many there are and how many environments each steps. They
// set the run's layout: count * envs rollout slots and as many sample slots per round
// (core/rollout_slot.h, core/sampling.h), which the results depend on; which actor process
// takes which slot, or where it runs, they do not. The rollout each PPO update trains on stays
// ppo.n_envs * ppo.n_steps whatever the layout.
struct ActorsConfig {
  int count = 1;               // actors of the run (`clrvis run` starts them on this machine)
  int envs = 1;                // environments per actor
  int max_chunk_steps = 1024;  // rows per RolloutChunk message
  Status Validate(const std::string& file) const;
};

void ReadFields(YamlFields* fields, EnvConfig* out);
void ReadFields(YamlFields* fields, ActorsConfig* out);
void ReadFields(YamlFields* fields, RenderConfig* out);
void ReadFields(YamlFields* fields, DdsConfig* out);
void ReadFields(YamlFields* fields, SecurityConfig* out);

}  // namespace clrvis
