#include "core/dds/rtps_ports.h"

#include <unistd.h>

namespace clrvis::dds {
namespace {

// a port's lock file is made by its listener and kept after it died; a port file without one
// was made by a sender (no listener yet), and a listener opening it takes it as it is
bool PortHasHadAListener(const std::string& shm_dir, int port) {
  return ::access((shm_dir + "/fastrtps_port" + std::to_string(port) + "_el").c_str(), F_OK) == 0;
}

}  // namespace

int UnusedParticipantId(int domain, int from, const std::string& shm_dir) {
  for (int id = from < 0 ? 0 : from; id < kParticipantsPerDomain; ++id) {
    if (!PortHasHadAListener(shm_dir, MetatrafficUnicastPort(domain, id)) &&
        !PortHasHadAListener(shm_dir, UserUnicastPort(domain, id))) {
      return id;
    }
  }
  return -1;
}

}  // namespace clrvis::dds
