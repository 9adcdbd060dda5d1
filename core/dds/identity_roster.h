// Who a secure participant is, from its GUID prefix alone. Fast DDS's PKI-DH plugin makes a
// participant's GUID prefix start with 47 bits of the SHA-256 of its certificate's subject,
// and refuses, in the handshake, a peer whose prefix does not match the certificate it proved
// it holds (DDS Security 1.1, 9.3.3). So the certificates of a keystore
// (identities/NAME/cert.pem: CN=NAME,OU=ROLE) name, by those 47 bits, the identity and the
// role of every participant that authenticated: what a sample's writer is, never what the
// sample says it is. A certificate that is not the identity CA's, or that its CRL revokes, is
// left out.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "core/dds/run_identity.h"
#include "core/status.h"

namespace clrvis::dds {

struct KnownIdentity {
  std::string name;          // CN
  std::string role;          // OU
  std::string organization;  // O: the keystore's
  std::string subject;       // RFC 2253
};

// The 6 first bytes of the GUID prefix Fast DDS gives a participant of the certificate
// `cert_pem`.
StatusOr<std::array<uint8_t, 6>> PrefixStartOf(const std::string& cert_pem);

// The identity of the certificate `cert_pem`: its CN, OU, O and subject.
StatusOr<KnownIdentity> IdentityOfCertificate(const std::string& cert_pem);

// Whether `cert_pem` was issued by the CA `ca_pem`, is within its validity and, given a CRL of
// the CA (`crl_pem` non-empty), not revoked; if not, OpenSSL's reason.
Status VerifyIssuedBy(const std::string& cert_pem, const std::string& ca_pem,
                      const std::string& crl_pem = "");

class IdentityRoster {
 public:
  // The identities of the keystore at `dir`; read again when a prefix is not found and the
  // folder identities/ changed since (an identity added while the run goes on).
  explicit IdentityRoster(std::string dir);

  // The identity whose certificate gave `prefix`, if the keystore has it. Thread-safe.
  bool Find(const GuidPrefix& prefix, KnownIdentity* found);
  // how many identities were read at the last reading
  size_t size() const;

 private:
  void Read();  // with mutex_ held

  const std::string dir_;
  mutable std::mutex mutex_;
  long long read_mtime_ns_ = -1;  // of identities/ at the last reading
  std::map<std::array<uint8_t, 6>, KnownIdentity> by_prefix_;
};

}  // namespace clrvis::dds
