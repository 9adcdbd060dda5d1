#include "deploy/security/pki.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cctype>
#include <memory>

#include "core/dds/identity_roster.h"

namespace clrvis::cli::pki {

namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Crl = std::unique_ptr<X509_CRL, Deleter<X509_CRL, X509_CRL_free>>;
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Integer = std::unique_ptr<ASN1_INTEGER, Deleter<ASN1_INTEGER, ASN1_INTEGER_free>>;
using Time = std::unique_ptr<ASN1_TIME, Deleter<ASN1_TIME, ASN1_TIME_free>>;

// OpenSSL's last error, as text, after `what`
Status OpenSslError(const std::string& what) {
  char text[256] = "unknown error";
  if (const unsigned long e = ERR_get_error(); e != 0) ERR_error_string_n(e, text, sizeof(text));
  ERR_clear_error();
  return Internal(what + " (OpenSSL: " + text + ")");
}

std::string BioText(BIO* bio) {
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(bio, &mem);
  return mem == nullptr ? std::string() : std::string(mem->data, mem->length);
}

Bio MemoryOf(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

StatusOr<Cert> ReadCertificate(const std::string& pem) {
  Bio bio = MemoryOf(pem);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) return OpenSslError("not a PEM certificate");
  return cert;
}

StatusOr<Key> ReadKey(const std::string& pem) {
  Bio bio = MemoryOf(pem);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) return OpenSslError("not a PEM private key");
  return key;
}

StatusOr<Crl> ReadCrl(const std::string& pem) {
  Bio bio = MemoryOf(pem);
  Crl crl(PEM_read_bio_X509_CRL(bio.get(), nullptr, nullptr, nullptr));
  if (!crl) return OpenSslError("not a PEM certificate revocation list");
  return crl;
}

std::string HexOf(const ASN1_INTEGER* serial) {
  BIGNUM* bn = ASN1_INTEGER_to_BN(serial, nullptr);
  char* hex = BN_bn2hex(bn);
  std::string out = hex == nullptr ? "" : hex;
  OPENSSL_free(hex);
  BN_free(bn);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

StatusOr<Integer> IntegerOfHex(const std::string& hex) {
  BIGNUM* bn = nullptr;
  if (BN_hex2bn(&bn, hex.c_str()) == 0) return InvalidArgument("'" + hex + "' is not hex");
  Integer serial(BN_to_ASN1_INTEGER(bn, nullptr));
  BN_free(bn);
  if (!serial) return OpenSslError("cannot make a serial number");
  return serial;
}

std::time_t TimeOf(const ASN1_TIME* t) {
  struct tm tm {};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return timegm(&tm);
}

Status AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr) return OpenSslError(std::string("cannot make extension ") + value);
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  return ok == 1 ? Status::Ok() : OpenSslError("cannot add a certificate extension");
}

void AddEntry(X509_NAME* name, const char* field, const std::string& value) {
  if (value.empty()) return;
  X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1, 0);
}

}  // namespace

StatusOr<KeyAndCertificate> NewCertificate(const Subject& subject, const Validity& validity,
                                           const KeyAndCertificate* issuer) {
  Key key(EVP_EC_gen("P-256"));
  if (!key) return OpenSslError("cannot make an EC P-256 key");
  Cert issuer_cert;
  Key issuer_key;
  if (issuer != nullptr) {
    CLRVIS_ASSIGN_OR_RETURN(issuer_cert, ReadCertificate(issuer->cert_pem));
    CLRVIS_ASSIGN_OR_RETURN(issuer_key, ReadKey(issuer->key_pem));
  }
  Cert cert(X509_new());
  if (!cert) return OpenSslError("cannot allocate a certificate");
  X509_set_version(cert.get(), 2);
  unsigned char serial[16];
  if (RAND_bytes(serial, sizeof(serial)) != 1) return OpenSslError("no random serial number");
  serial[0] &= 0x7f;  // a positive integer
  serial[0] |= 0x10;  // of 16 bytes: every serial has 31-32 hex digits
  BIGNUM* bn = BN_bin2bn(serial, sizeof(serial), nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  std::time_t not_before = validity.not_before, not_after = validity.not_after;
  X509_time_adj_ex(X509_getm_notBefore(cert.get()), 0, 0, &not_before);
  X509_time_adj_ex(X509_getm_notAfter(cert.get()), 0, 0, &not_after);
  X509_set_pubkey(cert.get(), key.get());
  X509_NAME* name = X509_get_subject_name(cert.get());
  AddEntry(name, "O", subject.organization);
  AddEntry(name, "OU", subject.unit);
  AddEntry(name, "CN", subject.common_name);
  X509* signer = issuer == nullptr ? cert.get() : issuer_cert.get();
  X509_set_issuer_name(cert.get(), X509_get_subject_name(signer));
  if (issuer == nullptr) {
    CLRVIS_RETURN_IF_ERROR(
        AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE,pathlen:0"));
    CLRVIS_RETURN_IF_ERROR(AddExtension(cert.get(), signer, NID_key_usage,
                                        "critical,digitalSignature,keyCertSign,cRLSign"));
  } else {
    CLRVIS_RETURN_IF_ERROR(
        AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE"));
    CLRVIS_RETURN_IF_ERROR(
        AddExtension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement"));
  }
  CLRVIS_RETURN_IF_ERROR(AddExtension(cert.get(), signer, NID_subject_key_identifier, "hash"));
  if (X509_sign(cert.get(), issuer == nullptr ? key.get() : issuer_key.get(), EVP_sha256()) == 0) {
    return OpenSslError("cannot sign the certificate of '" + subject.common_name + "'");
  }
  Bio key_out(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(key_out.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr);
  Bio cert_out(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(cert_out.get(), cert.get());
  return KeyAndCertificate{BioText(key_out.get()), BioText(cert_out.get())};
}

StatusOr<std::string> SignDocument(const std::string& text, const KeyAndCertificate& signer) {
  CLRVIS_ASSIGN_OR_RETURN(Cert cert, ReadCertificate(signer.cert_pem));
  CLRVIS_ASSIGN_OR_RETURN(Key key, ReadKey(signer.key_pem));
  const int flags = PKCS7_DETACHED | PKCS7_STREAM | PKCS7_TEXT;
  Bio in = MemoryOf(text);
  Pkcs7 p7(PKCS7_sign(cert.get(), key.get(), nullptr, in.get(), flags));
  if (!p7) return OpenSslError("cannot sign a document");
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) {
    return OpenSslError("cannot write a signed document");
  }
  return BioText(out.get());
}

StatusOr<std::string> VerifySignedDocument(const std::string& signed_text,
                                           const std::string& signer_pem) {
  CLRVIS_ASSIGN_OR_RETURN(Cert signer, ReadCertificate(signer_pem));
  Bio in = MemoryOf(signed_text);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) return OpenSslError("not an S/MIME document");
  // the signature checked against `signer` alone, never against a certificate the document
  // carries (what CVE-2023-24010 let through)
  STACK_OF(X509)* signers = sk_X509_new_null();
  sk_X509_push(signers, signer.get());
  Bio out(BIO_new(BIO_s_mem()));
  const int ok = PKCS7_verify(p7.get(), signers, nullptr, content, out.get(),
                              PKCS7_TEXT | PKCS7_NOVERIFY | PKCS7_NOINTERN);
  sk_X509_free(signers);
  if (ok != 1) return OpenSslError("the document is not signed by that certificate");
  return BioText(out.get());
}

StatusOr<CertificateFacts> FactsOf(const std::string& cert_pem) {
  CLRVIS_ASSIGN_OR_RETURN(Cert cert, ReadCertificate(cert_pem));
  CLRVIS_ASSIGN_OR_RETURN(const dds::KnownIdentity id, dds::IdentityOfCertificate(cert_pem));
  CertificateFacts f;
  f.subject = id.subject;
  f.parts = {id.name, id.role, id.organization};
  f.serial_hex = HexOf(X509_get0_serialNumber(cert.get()));
  f.not_before = TimeOf(X509_get0_notBefore(cert.get()));
  f.not_after = TimeOf(X509_get0_notAfter(cert.get()));
  return f;
}

StatusOr<std::string> NewCrl(const KeyAndCertificate& ca,
                             const std::vector<std::string>& revoked_serials_hex,
                             const Validity& validity) {
  CLRVIS_ASSIGN_OR_RETURN(Cert cert, ReadCertificate(ca.cert_pem));
  CLRVIS_ASSIGN_OR_RETURN(Key key, ReadKey(ca.key_pem));
  Crl crl(X509_CRL_new());
  if (!crl) return OpenSslError("cannot allocate a CRL");
  X509_CRL_set_version(crl.get(), 1);
  X509_CRL_set_issuer_name(crl.get(), X509_get_subject_name(cert.get()));
  Time last(ASN1_TIME_set(nullptr, validity.not_before));
  Time next(ASN1_TIME_set(nullptr, validity.not_after));
  X509_CRL_set1_lastUpdate(crl.get(), last.get());
  X509_CRL_set1_nextUpdate(crl.get(), next.get());
  for (const std::string& hex : revoked_serials_hex) {
    CLRVIS_ASSIGN_OR_RETURN(Integer serial, IntegerOfHex(hex));
    X509_REVOKED* entry = X509_REVOKED_new();
    X509_REVOKED_set_serialNumber(entry, serial.get());
    X509_REVOKED_set_revocationDate(entry, last.get());
    X509_CRL_add0_revoked(crl.get(), entry);
  }
  X509_CRL_sort(crl.get());
  if (X509_CRL_sign(crl.get(), key.get(), EVP_sha256()) == 0) {
    return OpenSslError("cannot sign the CRL");
  }
  Bio out(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509_CRL(out.get(), crl.get());
  return BioText(out.get());
}

StatusOr<std::vector<std::string>> RevokedSerials(const std::string& crl_pem) {
  CLRVIS_ASSIGN_OR_RETURN(Crl crl, ReadCrl(crl_pem));
  std::vector<std::string> serials;
  const STACK_OF(X509_REVOKED)* revoked = X509_CRL_get_REVOKED(crl.get());
  for (int i = 0; i < sk_X509_REVOKED_num(revoked); ++i) {
    serials.push_back(HexOf(X509_REVOKED_get0_serialNumber(sk_X509_REVOKED_value(revoked, i))));
  }
  return serials;
}

std::string IsoTime(std::time_t t) {
  char s[32];
  struct tm tm {};
  gmtime_r(&t, &tm);
  std::strftime(s, sizeof(s), "%Y-%m-%dT%H:%M:%S", &tm);
  return s;
}

}  // namespace clrvis::cli::pki
