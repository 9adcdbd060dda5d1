#include "core/dds/rtps_ports.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace clrvis::dds {
namespace {

enum class PortState { kNone, kLive, kDead };

// A port's lock file is made by its listener, held while it lives and left when it is killed;
// a port file without one was made by a sender (a listener opening it takes it as it is).
PortState StateOf(const std::string& shm_dir, int port) {
  const std::string lock = shm_dir + "/fastrtps_port" + std::to_string(port) + "_el";
  const int fd = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return PortState::kNone;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);  // drops the lock again
  return free ? PortState::kDead : PortState::kLive;
}

}  // namespace

int UnusedParticipantId(int domain, int from, const std::string& shm_dir) {
  bool dead = false;
  int unused = -1;
  for (int id = 0; id < kParticipantsPerDomain; ++id) {
    const PortState meta = StateOf(shm_dir, MetatrafficUnicastPort(domain, id));
    const PortState user = StateOf(shm_dir, UserUnicastPort(domain, id));
    dead = dead || meta == PortState::kDead || user == PortState::kDead;
    if (unused < 0 && id >= from && meta == PortState::kNone && user == PortState::kNone) {
      unused = id;
    }
  }
  return dead ? unused : -1;
}

}  // namespace clrvis::dds
