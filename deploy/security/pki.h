// The public-key pieces of a DDS Security keystore (deploy/security/keystore.h), with OpenSSL: EC
// P-256 keys, X.509 certificates (a self-signed CA, or one issued by a CA), S/MIME signatures of
// documents (what Fast DDS's Access-Permissions plugin reads), and certificate revocation
// lists (what its PKI-DH plugin checks with `identity_crl`). Everything is PEM text in memory;
// the keystore writes the files.
#pragma once

#include <ctime>
#include <string>
#include <vector>

#include "core/status.h"

namespace clrvis::cli::pki {

struct Validity {
  std::time_t not_before = 0, not_after = 0;
};

// A subject's parts: CN (a CA's or an identity's name), OU (an identity's role; empty for a
// CA), O (the keystore's organization, "CLRVis keystore 0a1b2c3d").
struct Subject {
  std::string common_name, unit, organization;
};

struct KeyAndCertificate {
  std::string key_pem, cert_pem;
};

// A new key and a certificate of it: self-signed as a CA when `issuer` is empty, else an
// identity's (digital signature, key agreement; not a CA) issued by `issuer`, a CA's key and
// certificate.
StatusOr<KeyAndCertificate> NewCertificate(const Subject& subject, const Validity& validity,
                                           const KeyAndCertificate* issuer);

// `text` signed as S/MIME with the text detached (as `openssl smime -sign -text` would), by
// the key and certificate `signer`.
StatusOr<std::string> SignDocument(const std::string& text, const KeyAndCertificate& signer);

// The signed text of the S/MIME document `signed_text`, if its signature is by the
// certificate `signer_pem` itself (not merely by a certificate the signer issued).
StatusOr<std::string> VerifySignedDocument(const std::string& signed_text,
                                           const std::string& signer_pem);

// (Whether a certificate is a CA's and not revoked: dds::VerifyIssuedBy,
// core/dds/identity_roster.h, which the participants' roster uses too.)

struct CertificateFacts {
  std::string subject;     // RFC 2253 ("CN=actor,OU=actor,O=CLRVis keystore 0a1b2c3d")
  Subject parts;           // its CN, OU and O
  std::string serial_hex;  // lower-case hex, no leading zeros
  std::time_t not_before = 0, not_after = 0;
};
StatusOr<CertificateFacts> FactsOf(const std::string& cert_pem);

// A CRL of the CA `ca` revoking the certificates of `revoked_serials_hex` (as FactsOf gives
// them), valid from `validity.not_before` to `validity.not_after` (its next update).
StatusOr<std::string> NewCrl(const KeyAndCertificate& ca,
                             const std::vector<std::string>& revoked_serials_hex,
                             const Validity& validity);

// The serial numbers a CRL revokes (FactsOf's form).
StatusOr<std::vector<std::string>> RevokedSerials(const std::string& crl_pem);

// "2026-12-23T22:41:16": UTC, as DDS Security's permissions documents write a validity.
std::string IsoTime(std::time_t t);

}  // namespace clrvis::cli::pki
