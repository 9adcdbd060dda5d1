// `clrvis security init|add|revoke|renew|export`: the keystores of DDS Security (layout:
// core/dds/security.h), as SROS2 makes them for ROS 2, with two CAs kept apart:
//
// - the **offline CA folder** (`security init DIR --ca CADIR`; default DIR.ca) holds the two
//   CAs' keys: the identity CA, which issues one certificate per node or host
//   (CN=NAME,OU=ROLE), and the permissions CA, which signs the governance and each identity's
//   permissions and issues nothing (so that no node's key can sign permissions Fast DDS 2.9.1
//   accepts: CVE-2023-24010). It is needed only to add, revoke or renew an identity; keep it
//   off the hosts that run nodes;
// - the **runtime keystore** DIR holds both CAs' certificates, the identity CA's CRL, the
//   signed governance and the identities (each one's key 0600 in a 0700 folder). Nodes run with
//   it, and refuse it if it holds a private key at its top.
//
// `init` makes one identity per node role, named after it (learner, embedder, labeler, actor,
// launcher); a recorder or a replayer only on request (`add NAME --role recorder`). Nothing is
// ever overwritten; a revoked identity's folder moves to DIR/revoked/.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis::cli {

// The offline CA folder's files.
struct CaFiles {
  std::string identity_cert, identity_key, permissions_cert, permissions_key, crl;
};
CaFiles CaFilesOf(const std::string& ca_dir);

// The CA folder of the keystore `dir` when none is named: DIR.ca beside it.
std::string DefaultCaDir(const std::string& dir);

struct KeystoreOptions {
  std::string dir;     // the runtime keystore: created, must not hold a keystore yet
  std::string ca_dir;  // the offline CA folder: created, new; empty: DefaultCaDir(dir)
  int days = 180;      // validity of each identity's certificate and permissions
  int ca_days = 3650;  // validity of the two CAs and of the CRL
  // every identity with per-run grants only (IdentityOptions::per_run_only): every run then
  // needs `clrvis run --permissions-ca`
  bool per_run_only = false;
};

// The options of a keystore at `dir`, everything else the default.
inline KeystoreOptions KeystoreAt(const std::string& dir) {
  KeystoreOptions o;
  o.dir = dir;
  return o;
}

// The identities `init` makes: one per node role, and the launcher (`clrvis run`, `status`).
std::vector<std::string> DefaultIdentities();

// What was made: the identity CA's subject, for the command to print.
StatusOr<std::string> InitKeystore(const KeystoreOptions& options);

struct IdentityOptions {
  std::string dir, ca_dir;  // the runtime keystore and its CA folder (empty: DefaultCaDir)
  std::string name;         // core/dds/security.h IsIdentityName: "actor-host3"
  std::string role;         // one of core/dds/roles.h; for renew: empty (the certificate's)
  int days = 180;
  // Its standing permissions grant no run's partition (core/dds/roles.h kNoRunPartition): a
  // stolen copy of its files joins no run; each run it serves grants it that run's partition
  // (GrantPartition). Not for a recorder or replayer (theirs are the capture partitions). Renew
  // keeps what the identity had.
  bool per_run_only = false;
};

// The options of the identity `name` (of `role`) of the keystore at `dir`, everything else the
// default.
inline IdentityOptions IdentityIn(const std::string& dir, const std::string& name,
                                  const std::string& role = "") {
  IdentityOptions o;
  o.dir = dir;
  o.name = name;
  o.role = role;
  return o;
}

// A new identity NAME of ROLE: a key, a certificate of the identity CA, and ROLE's permissions
// signed by the permissions CA. Its certificate's subject, for the command to print.
StatusOr<std::string> AddIdentity(const IdentityOptions& options);

// NAME's certificate in the identity CA's CRL (DIR's copy replaced atomically: copy it to
// every host, as docs/running.md says), its folder moved to DIR/revoked/NAME.SERIAL. A participant
// refuses a revoked certificate at its next handshake (Fast DDS's `identity_crl`), its own too.
Status RevokeIdentity(const IdentityOptions& options);

// NAME made again with a new key and certificate of the same role for `days`, and the old one
// revoked.
StatusOr<std::string> RenewIdentity(const IdentityOptions& options);

struct PartitionGrant {
  std::string dir, ca_dir;  // the runtime keystore and its CA folder (empty: DefaultCaDir)
  std::string name;         // an identity of the keystore, not a replayer or recorder
  std::string partition;    // one partition's name (no pattern), not a capture partition nor
                            // kNoRunPartition
};

// NAME's permissions for one partition only: the topics of its certificate's role, there and
// nowhere else, valid until its certificate expires, signed by the permissions CA of the CA
// folder (only its permissions CA is read). What `clrvis run --permissions-ca` gives each of a
// run's nodes for the run's partition, and `security grant` a node on another host. The S/MIME
// text of the signed document (what a node's --permissions FILE holds).
StatusOr<std::string> GrantPartition(const PartitionGrant& grant);

// A keystore for one host: the CAs' certificates, the CRL, the signed governance, every
// identity's certificate (so that the host's nodes know who each peer is:
// core/dds/identity_roster.h), and the key and permissions of the identities named; never a
// CA's key. Into the new folder `out` (0700).
Status ExportKeystore(const std::string& dir, const std::vector<std::string>& identities,
                      const std::string& out);

}  // namespace clrvis::cli
