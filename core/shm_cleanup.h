// Fast DDS's shared-memory files that no living process holds. Every segment
// (/dev/shm/fastrtps_<16 hex>, 64 MiB a participant here) and every port
// (/dev/shm/fastrtps_port<N>, with sem.fastrtps_port<N>_mutex) has a lock file beside it, NAME_el,
// that its owner keeps flock'ed while it lives; a process killed with SIGKILL leaves them all
// behind. (Fast DDS's own `fastdds shm clean` uses the same rule; this is written here so the
// launcher needs no Python tool.) Files younger than `min_age_s` are left alone: a participant
// starting in another process may not have locked its new file yet.
#pragma once

#include <string>
#include <vector>

namespace clrvis {

struct ShmCleanup {
  std::vector<std::string> removed;  // file names, in /dev/shm
  int in_use = 0;                    // segments and ports some process holds
};

// Which zombie files to remove: segments alone while the peers that sent to a dead participant
// live (they keep its ports open, and a port file left tells a new participant not to take its
// id: core/dds/rtps_ports.h), or ports too.
enum class ShmZombies { kSegments, kSegmentsAndPorts };

// Removes the zombie segments (and ports) in `dir` (default /dev/shm). Never fails: a file it
// cannot remove is left (and not listed).
ShmCleanup CleanStaleShm(double min_age_s = 5.0, const std::string& dir = "/dev/shm",
                         ShmZombies which = ShmZombies::kSegmentsAndPorts);

}  // namespace clrvis
