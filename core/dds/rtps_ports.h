// The RTPS well-known ports of a domain (PB 7400, DG 250, PG 2, d0 0, d1 10, d3 11) and which
// participant id a new participant of this host takes.
//
// Why a participant id is chosen here, not by Fast DDS: Fast DDS 2.9 gives a process's first
// participant id 0 and moves on only from ports that are busy, so a node restarted after a
// SIGKILL takes the dead one's id and its shared-memory ports (/dev/shm/fastrtps_port<N>), which
// it makes anew. Every process that sent to the dead node keeps the old port open (it is found
// dead only if it was killed while waiting for a message, not while handling one), so what they
// send the new node goes into a ring nobody reads: a restarted actor then never got the policy
// (its discovery finished, its weights never came). A new participant of a profile with shared
// memory, where a dead participant's ports are left, takes the lowest id none of whose unicast
// ports has a listener's lock file (/dev/shm/fastrtps_port<N>_el), living or dead (the launcher
// keeps a dead node's port files while its run lives: deploy/run/supervisor.h). A port file
// without a lock file was made by a sender; a new listener opens it as it is (Fast DDS makes anew
// only a port whose lock file is there and unheld). With no dead participant's ports in the
// domain Fast DDS chooses, as it always did: nodes starting at the same moment (a run, a resume)
// would otherwise all pick the same lowest id, and those that lose the race to lock its ports
// announce ports another participant holds.
#pragma once

#include <string>

namespace clrvis::dds {

// participant ids whose ports fit in a domain's block of 250 (the last: 7400 + 250 d + 249)
inline constexpr int kParticipantsPerDomain = 120;

inline int DiscoveryMulticastPort(int domain) { return 7400 + 250 * domain; }
inline int MetatrafficUnicastPort(int domain, int participant) {
  return 7400 + 250 * domain + 10 + 2 * participant;
}
inline int UserUnicastPort(int domain, int participant) {
  return 7400 + 250 * domain + 11 + 2 * participant;
}

// If a dead participant's port lock file of `domain` is in `shm_dir`: the lowest participant id,
// from `from` on, neither of whose unicast ports has a lock file (-1 if every id below
// kParticipantsPerDomain has one). Otherwise -1: Fast DDS chooses.
int UnusedParticipantId(int domain, int from = 0, const std::string& shm_dir = "/dev/shm");

}  // namespace clrvis::dds
