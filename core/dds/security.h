// DDS Security for a run's participants (Fast DDS's builtin plugins: PKI-DH authentication,
// Access-Permissions access control, AES-GCM-GMAC cryptography), from a keystore made by
// `clrvis security init DIR` (deploy/keystore.h):
//
//   DIR/ca.cert.pem                      the run's CA: identities and documents are signed by it
//   DIR/governance.p7s                   what is protected (everything: no unauthenticated
//                                        participant, discovery and data encrypted)
//   DIR/identities/ROLE/cert.pem         ROLE's identity certificate (core/dds/roles.h)
//   DIR/identities/ROLE/key.pem          its private key (0600)
//   DIR/identities/ROLE/permissions.p7s  the topics ROLE may publish and subscribe
//   DIR/ca.key.pem                       the CA's key (0600): stays where the keystore was made
//
// A participant with a keystore authenticates every other participant against the CA, and
// accepts an endpoint only if the other side's signed permissions allow it; one without
// security, or with another CA's certificates, never matches any of the run's endpoints.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/status.h"

namespace clrvis::dds {

struct KeystoreFiles {
  std::string ca_cert, ca_key, governance;  // the keystore's
  std::string cert, key, permissions;       // the identity's
  std::string identity_dir;                 // DIR/identities/ROLE
};

// The files of `identity` in the keystore at `dir` (absolute paths when `dir` is).
KeystoreFiles KeystoreFilesOf(const std::string& dir, const std::string& identity);

// Whether a participant can use `identity` of the keystore at `dir`: the role is known, its
// files exist and are readable, and its private key is readable by its owner only. Names the
// file and what is wrong (a key others can read: "chmod 600 FILE").
Status CheckKeystore(const std::string& dir, const std::string& identity);

// The Fast DDS participant properties (name, value) that turn on authentication, access
// control and encryption with `identity` of the keystore at `dir` (an absolute path).
std::vector<std::pair<std::string, std::string>> SecurityProperties(const std::string& dir,
                                                                    const std::string& identity);

}  // namespace clrvis::dds
