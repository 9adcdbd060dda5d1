// ParticipantOptions: what a participant is made with (domain, partition, peers, security),
// and the one place a run config's dds and security sections, with a command line's overrides,
// become them; the refusal of a run across hosts without DDS Security. Plain values: no Fast
// DDS here.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/status.h"

namespace clrvis::dds {

struct ParticipantOptions {
  // Fast DDS XML profile file; empty means DefaultProfileFile() (the built-in one).
  std::string profile_file;
  // participant profile inside that file
  std::string profile_name = "clrvis_participant";
  // DDS domain; runs on one machine that must not see each other use different domains
  int domain_id = 0;
  // shown by discovery tools ("actor-0", "learner")
  std::string name = "clrvis";
  // DDS partition of every writer and reader; only endpoints of the same partition match.
  // Empty: the default partition. Lets runs (or tests) share a domain without crosstalk.
  std::string partition;
  // Hosts to announce this participant to by unicast ("10.0.0.5" or "10.0.0.5:7412"; without
  // a port, the domain's discovery ports of participants 0..15), besides multicast: for hosts
  // multicast does not reach.
  std::vector<std::string> peers;
  // "HOST:PORT" of a Fast DDS discovery server (fast-discovery-server -i 0): the participant
  // becomes its client and finds the others through it, no multicast needed. Empty: none.
  std::string discovery_server;
  // UDP on 127.0.0.1 only (the profile's UDP transports restricted to it, discovery by unicast
  // to this host's participants besides shared memory): a one-host run without DDS Security,
  // which nothing off the machine can join or read
  bool loopback_only = false;
  // what this participant is ("learner", "actor", ...: core/dds/roles.h). Empty: with a
  // keystore, the role its identity's certificate names; without, `identity`.
  std::string role;
  // DDS Security (core/dds/security.h): the keystore's folder (absolute), and which of its
  // identities this participant is ("learner", "actor-host3", ...; empty: `role`), whose
  // certificate must name `role`. Empty keystore: no security.
  std::string keystore;
  std::string identity;
  // A signed permissions document to use instead of the identity's standing one (its
  // permissions.p7s): one run's, for its partition only (deploy/security/keystore.h
  // GrantPartition). Empty: the standing one.
  std::string permissions;
  // Without a keystore: the run's id (core/dds/run_identity.h, 14 hex digits). The
  // participant's GUID prefix then says its run and role (`identity`), and its readers take
  // samples only from the run's writers of the topic's roles. Empty: every writer is taken.
  std::string run_id;
  // how long a node may take to meet every role it works with (core/dds/peer_watch.h);
  // 0: for ever
  double discovery_deadline_s = 0;
  // how many participants the node made before this one, each given up when its discovery
  // stalled (said in the node's status as discovery_restarts)
  int discovery_restarts = 0;
};

// What a command line may change of a run config's dds section (empty or negative: keep).
struct DdsOverrides {
  int domain_id = -1;
  std::string partition;
  std::vector<std::string> peers;
  std::string discovery_server;
  bool loopback_only = false;  // (ParticipantOptions::loopback_only)
  std::string keystore;        // overrides security.keystore
  std::string identity;        // the keystore's identity to use (default: the node's role)
  std::string permissions;     // (ParticipantOptions::permissions)
  std::string run_id;          // (ParticipantOptions::run_id)
  // a run across hosts without a keystore: said explicitly (otherwise refused)
  bool insecure = false;
};

// The options of a participant named `name` of `role` (empty: `name`) of a run with these dds
// and security sections and overrides, as the overrides' identity of the keystore (none: the
// role's own): the one place a run config becomes participant options.
ParticipantOptions ParticipantOptionsFor(const DdsConfig& config, const SecurityConfig& security,
                                         const DdsOverrides& overrides, const std::string& name,
                                         const std::string& role = "");

// The refusal of a run across hosts with neither a keystore nor --insecure, naming both ways out.
Status AcrossHostsWithoutSecurity();

// Whether participants with these options would talk to other hosts (peers, a discovery
// server, or not restricted to loopback) without DDS Security, and nobody said --insecure:
// refused, naming the way out.
Status CheckSecureAcrossHosts(const ParticipantOptions& options, bool insecure);

// The XML profile file to use: $CLRVIS_DDS_PROFILE if set, else "": the profile compiled into
// the binary (deploy/profiles/clrvis.xml, core/dds/builtin_profile.h).
std::string DefaultProfileFile();

}  // namespace clrvis::dds
