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
// memory therefore takes the lowest id none of whose unicast ports has a listener's lock file
// (/dev/shm/fastrtps_port<N>_el) — a living participant's or one a dead participant left (the
// launcher keeps a dead node's port files while its run lives: deploy/run/supervisor.h). A port
// file without a lock file was made by a sender; a new listener opens it as it is (Fast DDS
// makes anew only a port whose lock file is there and unheld), so its id may be taken.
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

// The lowest participant id of `domain`, from `from` on, neither of whose unicast ports has a
// lock file in `shm_dir`; -1 if every id below kParticipantsPerDomain has one.
int UnusedParticipantId(int domain, int from = 0, const std::string& shm_dir = "/dev/shm");

}  // namespace clrvis::dds
