#include "core/dds/participant_options.h"

#include <cstdlib>

namespace clrvis::dds {

ParticipantOptions ParticipantOptionsFor(const DdsConfig& config, const SecurityConfig& security,
                                         const DdsOverrides& overrides, const std::string& name,
                                         const std::string& role) {
  ParticipantOptions o;
  o.profile_file = config.profile_file;
  o.profile_name = config.profile;
  o.domain_id = overrides.domain_id >= 0 ? overrides.domain_id : config.domain_id;
  o.partition = overrides.partition;
  o.name = name;
  o.peers = overrides.peers.empty() ? config.peers : overrides.peers;
  o.discovery_server =
      overrides.discovery_server.empty() ? config.discovery_server : overrides.discovery_server;
  o.loopback_only = overrides.loopback_only;
  o.keystore = overrides.keystore.empty() ? security.keystore : overrides.keystore;
  o.role = role.empty() ? name : role;
  o.identity = overrides.identity.empty() ? o.role : overrides.identity;
  o.permissions = overrides.permissions;
  o.run_id = overrides.run_id;
  o.discovery_deadline_s = config.discovery_deadline_s;
  return o;
}

Status AcrossHostsWithoutSecurity() {
  return FailedPrecondition(
      "a run across hosts (peers, a discovery server, or actors started elsewhere) uses DDS "
      "Security: give it a keystore (security.keystore in the config, or --keystore DIR; made by "
      "`clrvis security init DIR`), or say --insecure to let anyone on the network join it");
}

Status CheckSecureAcrossHosts(const ParticipantOptions& o, bool insecure) {
  const bool across_hosts = !o.peers.empty() || !o.discovery_server.empty();
  if (!across_hosts || !o.keystore.empty() || insecure) return Status::Ok();
  return AcrossHostsWithoutSecurity();
}

std::string DefaultProfileFile() {
  if (const char* env = std::getenv("CLRVIS_DDS_PROFILE"); env != nullptr && *env != '\0') {
    return env;
  }
  return "";
}

}  // namespace clrvis::dds
