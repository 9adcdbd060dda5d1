// DDS Security for a run's participants (Fast DDS's builtin plugins: PKI-DH authentication,
// Access-Permissions access control, AES-GCM-GMAC cryptography), from a runtime keystore made
// by `clrvis security init DIR` (deploy/security/keystore.h):
//
//   DIR/identity_ca.cert.pem             the identity CA: it issues the nodes' certificates
//   DIR/permissions_ca.cert.pem          the permissions CA: it signs the governance and every
//                                        permissions document, and issues no certificate, so
//                                        a node's own key cannot sign permissions that verify
//                                        (CVE-2023-24010: Fast DDS 2.9.1 takes any signer that
//                                        chains to the permissions CA)
//   DIR/identity_crl.pem                 the identity CA's revocation list
//   DIR/governance.p7s                   what is protected (everything: no unauthenticated
//                                        participant, discovery and data encrypted)
//   DIR/identities/NAME/cert.pem         NAME's certificate: CN=NAME,OU=ROLE,O=the keystore's
//   DIR/identities/NAME/key.pem          its private key (0600; only on NAME's hosts)
//   DIR/identities/NAME/permissions.p7s  the topics ROLE may publish and subscribe
//
// The CAs' private keys are never in it: `security init` writes them into a folder of their
// own (kept offline), and a participant refuses a keystore that holds a private key at its top.
// A participant with a keystore authenticates every other participant against the identity
// CA and its CRL, and accepts an endpoint only if the other side's permissions, signed by the
// permissions CA, allow it; one without security, or with another keystore's certificates,
// never matches any of the run's endpoints.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/status.h"

namespace clrvis::dds {

struct KeystoreFiles {
  std::string identity_ca, permissions_ca, crl, governance;  // the keystore's
  std::string cert, key, permissions;                        // the identity's
  std::string identity_dir;                                  // DIR/identities/NAME
};

// The files of `identity` in the keystore at `dir` (absolute paths when `dir` is).
KeystoreFiles KeystoreFilesOf(const std::string& dir, const std::string& identity);

// Whether the signed permissions at `path` are an identity's with per-run grants only (their
// partition is kNoRunPartition, core/dds/roles.h): its standing permissions join no run.
StatusOr<bool> GrantsPerRunOnly(const std::string& path);

// Whether `name` can name an identity: 1-64 of a-z, 0-9, '.', '_', '-', starting with a letter
// or digit ("actor-host3").
bool IsIdentityName(const std::string& name);

// Whether a participant can use `identity` of the keystore at `dir`: its files exist and are
// readable, its private key is readable by its owner only, and the keystore holds no private
// key at its top (a CA's: those stay offline). Names the file and what is wrong (a key others
// can read: "chmod 600 FILE").
Status CheckKeystore(const std::string& dir, const std::string& identity);

// The role of `identity` of the keystore at `dir`: its certificate's OU.
StatusOr<std::string> RoleOfIdentity(const std::string& dir, const std::string& identity);

// The Fast DDS participant properties (name, value) that turn on authentication, access
// control and encryption with `identity` of the keystore at `dir` (an absolute path), and the
// signed permissions document `permissions` (absolute) if not empty, else the identity's own.
std::vector<std::pair<std::string, std::string>> SecurityProperties(
    const std::string& dir, const std::string& identity, const std::string& permissions = "");

}  // namespace clrvis::dds
