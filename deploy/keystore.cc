#include "deploy/keystore.h"

#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <memory>

#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "core/files.h"
#include "deploy/security_documents.h"

namespace clrvis::cli {

namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;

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

// A new file with `text`, created with `mode` (never over an existing one), fsync'd.
Status WriteNewFile(const std::string& path, const std::string& text, mode_t mode) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
  if (fd < 0) return IoError("cannot create '" + path + "': " + std::strerror(errno));
  Status s = WriteAll(fd, text.data(), text.size(), path);
  if (s.ok() && ::fsync(fd) != 0) s = IoError("cannot sync '" + path + "'");
  ::close(fd);
  return s;
}

Status MakePrivateFolder(const std::string& path) {
  if (::mkdir(path.c_str(), 0700) != 0 && errno != EEXIST) {
    return IoError("cannot create folder '" + path + "': " + std::strerror(errno));
  }
  return Status::Ok();
}

StatusOr<Key> NewKey() {
  Key key(EVP_EC_gen("P-256"));
  if (!key) return OpenSslError("cannot make an EC P-256 key");
  return key;
}

std::string PemOfKey(EVP_PKEY* key) {
  Bio bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr);
  return BioText(bio.get());
}

std::string PemOfCert(X509* cert) {
  Bio bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(bio.get(), cert);
  return BioText(bio.get());
}

std::string Rfc2253(X509_NAME* name) {
  Bio bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253);
  return BioText(bio.get());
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

struct Validity {
  std::time_t not_before, not_after;
};

// A certificate of `key` with subject CN=`common_name`,O=`organization`, signed by
// `issuer_key` (and named after `issuer`; itself when null: the CA).
StatusOr<Cert> NewCertificate(EVP_PKEY* key, const std::string& common_name,
                              const std::string& organization, const Validity& validity,
                              X509* issuer, EVP_PKEY* issuer_key) {
  Cert cert(X509_new());
  if (!cert) return OpenSslError("cannot allocate a certificate");
  X509_set_version(cert.get(), 2);
  unsigned char serial[16];
  if (RAND_bytes(serial, sizeof(serial)) != 1) return OpenSslError("no random serial number");
  serial[0] &= 0x7f;  // a positive integer
  BIGNUM* bn = BN_bin2bn(serial, sizeof(serial), nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  std::time_t not_before = validity.not_before, not_after = validity.not_after;
  X509_time_adj_ex(X509_getm_notBefore(cert.get()), 0, 0, &not_before);
  X509_time_adj_ex(X509_getm_notAfter(cert.get()), 0, 0, &not_after);
  X509_set_pubkey(cert.get(), key);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(organization.c_str()), -1, -1,
                             0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1,
                             0);
  X509* signer = issuer == nullptr ? cert.get() : issuer;
  X509_set_issuer_name(cert.get(), X509_get_subject_name(signer));
  if (issuer == nullptr) {
    CLRVIS_RETURN_IF_ERROR(
        AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE"));
    CLRVIS_RETURN_IF_ERROR(AddExtension(cert.get(), signer, NID_key_usage,
                                        "critical,digitalSignature,keyCertSign,cRLSign"));
  } else {
    CLRVIS_RETURN_IF_ERROR(
        AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE"));
    CLRVIS_RETURN_IF_ERROR(
        AddExtension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement"));
  }
  CLRVIS_RETURN_IF_ERROR(AddExtension(cert.get(), signer, NID_subject_key_identifier, "hash"));
  if (X509_sign(cert.get(), issuer_key, EVP_sha256()) == 0) {
    return OpenSslError("cannot sign the certificate of '" + common_name + "'");
  }
  return cert;
}

// `text` signed by the CA as S/MIME with the text detached (openssl smime -sign -text)
StatusOr<std::string> SignDocument(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  const int flags = PKCS7_DETACHED | PKCS7_STREAM | PKCS7_TEXT;
  Bio in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  Pkcs7 p7(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags));
  if (!p7) return OpenSslError("cannot sign a document");
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) {
    return OpenSslError("cannot write a signed document");
  }
  return BioText(out.get());
}

std::string IsoTime(std::time_t t) {
  char s[32];
  std::strftime(s, sizeof(s), "%Y-%m-%dT%H:%M:%S", std::gmtime(&t));
  return s;
}

StatusOr<Cert> ReadCertificate(const std::string& path) {
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) return NotFound("cannot open certificate '" + path + "'");
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) return OpenSslError("'" + path + "' is not a PEM certificate");
  return cert;
}

}  // namespace

StatusOr<std::string> InitKeystore(const KeystoreOptions& options) {
  if (options.days < 1 || options.days > 36500) {
    return InvalidArgument("--days: expected 1..36500, got " + std::to_string(options.days));
  }
  const std::string dir = Absolute(options.dir);
  const dds::KeystoreFiles top = dds::KeystoreFilesOf(dir, "");
  if (PathExists(top.ca_cert) || PathExists(top.ca_key)) {
    return AlreadyExists("'" + dir + "' already holds a keystore (it is never overwritten)");
  }
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(ParentFolder(dir)));
  CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(dir));
  CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(dir + "/identities"));

  unsigned char tag[4];
  if (RAND_bytes(tag, sizeof(tag)) != 1) return OpenSslError("no random keystore id");
  char id[16];
  std::snprintf(id, sizeof(id), "%02x%02x%02x%02x", tag[0], tag[1], tag[2], tag[3]);
  const std::string organization = std::string("CLRVis keystore ") + id;
  const std::time_t now = std::time(nullptr);
  // an hour of slack for clocks of other hosts that run a little behind
  const Validity validity{now - 3600, now + static_cast<std::time_t>(options.days) * 86400};

  CLRVIS_ASSIGN_OR_RETURN(Key ca_key, NewKey());
  CLRVIS_ASSIGN_OR_RETURN(Cert ca, NewCertificate(ca_key.get(), "CLRVis CA", organization, validity,
                                                  nullptr, ca_key.get()));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(top.ca_key, PemOfKey(ca_key.get()), 0600));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(top.ca_cert, PemOfCert(ca.get()), 0644));
  const std::string governance = GovernanceXml();
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(dir + "/governance.xml", governance, 0644));
  CLRVIS_ASSIGN_OR_RETURN(const std::string signed_governance,
                          SignDocument(governance, ca.get(), ca_key.get()));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(top.governance, signed_governance, 0644));

  for (const dds::RoleTopics& role : dds::Roles()) {
    const dds::KeystoreFiles f = dds::KeystoreFilesOf(dir, role.role);
    CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(f.identity_dir));
    CLRVIS_ASSIGN_OR_RETURN(Key key, NewKey());
    CLRVIS_ASSIGN_OR_RETURN(Cert cert, NewCertificate(key.get(), role.role, organization, validity,
                                                      ca.get(), ca_key.get()));
    CLRVIS_RETURN_IF_ERROR(WriteNewFile(f.key, PemOfKey(key.get()), 0600));
    CLRVIS_RETURN_IF_ERROR(WriteNewFile(f.cert, PemOfCert(cert.get()), 0644));
    const std::string permissions =
        PermissionsXml(role, Rfc2253(X509_get_subject_name(cert.get())),
                       IsoTime(validity.not_before), IsoTime(validity.not_after));
    CLRVIS_RETURN_IF_ERROR(WriteNewFile(f.identity_dir + "/permissions.xml", permissions, 0644));
    CLRVIS_ASSIGN_OR_RETURN(const std::string signed_permissions,
                            SignDocument(permissions, ca.get(), ca_key.get()));
    CLRVIS_RETURN_IF_ERROR(WriteNewFile(f.permissions, signed_permissions, 0644));
  }
  CLRVIS_RETURN_IF_ERROR(SyncParentDirectory(top.ca_cert));
  return Rfc2253(X509_get_subject_name(ca.get()));
}

Status ExportKeystore(const std::string& dir, const std::vector<std::string>& identities,
                      const std::string& out) {
  if (identities.empty()) return InvalidArgument("name at least one identity to export");
  for (const std::string& identity : identities) {
    CLRVIS_RETURN_IF_ERROR(dds::CheckKeystore(dir, identity));
  }
  if (PathExists(out)) return AlreadyExists("'" + out + "' exists: export into a new folder");
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(ParentFolder(Absolute(out))));
  CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(out));
  CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(out + "/identities"));
  auto copy = [](const std::string& from, const std::string& to, mode_t mode) -> Status {
    CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(from, 1 << 20));
    return WriteNewFile(to, text, mode);
  };
  const dds::KeystoreFiles from_top = dds::KeystoreFilesOf(dir, "");
  const dds::KeystoreFiles to_top = dds::KeystoreFilesOf(out, "");
  CLRVIS_RETURN_IF_ERROR(copy(from_top.ca_cert, to_top.ca_cert, 0644));
  CLRVIS_RETURN_IF_ERROR(copy(from_top.governance, to_top.governance, 0644));
  for (const std::string& identity : identities) {
    const dds::KeystoreFiles from = dds::KeystoreFilesOf(dir, identity);
    const dds::KeystoreFiles to = dds::KeystoreFilesOf(out, identity);
    CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(to.identity_dir));
    CLRVIS_RETURN_IF_ERROR(copy(from.cert, to.cert, 0644));
    CLRVIS_RETURN_IF_ERROR(copy(from.key, to.key, 0600));
    CLRVIS_RETURN_IF_ERROR(copy(from.permissions, to.permissions, 0644));
  }
  return SyncParentDirectory(to_top.ca_cert);
}

StatusOr<std::string> CertificateSubject(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(Cert cert, ReadCertificate(path));
  return Rfc2253(X509_get_subject_name(cert.get()));
}

StatusOr<std::string> VerifySignedDocument(const std::string& signed_path,
                                           const std::string& ca_path) {
  CLRVIS_ASSIGN_OR_RETURN(Cert ca, ReadCertificate(ca_path));
  Bio in(BIO_new_file(signed_path.c_str(), "r"));
  if (!in) return NotFound("cannot open '" + signed_path + "'");
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) return OpenSslError("'" + signed_path + "' is not an S/MIME document");
  STACK_OF(X509)* signers = sk_X509_new_null();
  sk_X509_push(signers, ca.get());
  Bio out(BIO_new(BIO_s_mem()));
  const int ok = PKCS7_verify(p7.get(), signers, nullptr, content, out.get(),
                              PKCS7_TEXT | PKCS7_NOVERIFY | PKCS7_NOINTERN);
  sk_X509_free(signers);
  if (ok != 1) return OpenSslError("'" + signed_path + "' is not signed by '" + ca_path + "'");
  return BioText(out.get());
}

Status VerifyCertificate(const std::string& cert_path, const std::string& ca_path) {
  CLRVIS_ASSIGN_OR_RETURN(Cert ca, ReadCertificate(ca_path));
  CLRVIS_ASSIGN_OR_RETURN(Cert cert, ReadCertificate(cert_path));
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  StoreContext ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    return FailedPrecondition(
        "'" + cert_path + "' is not a valid certificate of the CA '" + ca_path +
        "': " + X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
  }
  return Status::Ok();
}

}  // namespace clrvis::cli
