// `clrvis security init DIR`: a keystore for DDS Security (layout: core/dds/security.h), as
// SROS2 makes one for ROS 2. With OpenSSL: a CA (EC P-256, self-signed), for every role of
// core/dds/roles.h an identity key and certificate signed by the CA, the governance document
// and each role's permissions document (deploy/security_documents.h) signed by the CA as
// S/MIME (what Fast DDS's Access-Permissions plugin reads). Private keys are 0600 in 0700
// folders; nothing is overwritten.
#pragma once

#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis::cli {

struct KeystoreOptions {
  std::string dir;  // created if missing; must not hold a keystore yet
  int days = 3650;  // validity of the certificates and permissions
};

// What was made: the CA's subject, for the command to print.
StatusOr<std::string> InitKeystore(const KeystoreOptions& options);

// A keystore for one host: the CA certificate, the signed governance and the identities named
// (their keys 0600), never the CA's key, copied from `dir` into the new folder `out` (0700) to
// carry to a host that runs those roles (README, "Actors across hosts").
Status ExportKeystore(const std::string& dir, const std::vector<std::string>& identities,
                      const std::string& out);

// The subject of the PEM certificate at `path` in RFC 2253 form ("CN=actor,O=...").
StatusOr<std::string> CertificateSubject(const std::string& path);

// Whether the S/MIME document at `signed_path` carries a valid signature by the CA certificate
// at `ca_path`; the signed text when it does.
StatusOr<std::string> VerifySignedDocument(const std::string& signed_path,
                                           const std::string& ca_path);

// Whether the PEM certificate at `cert_path` was issued and signed by the CA at `ca_path`.
Status VerifyCertificate(const std::string& cert_path, const std::string& ca_path);

}  // namespace clrvis::cli
