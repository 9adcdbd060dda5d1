#include "core/dds/identity_roster.h"

#include <dirent.h>
#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <sys/stat.h>

#include <memory>
#include <vector>

#include "core/dds/security.h"
#include "core/files.h"

namespace clrvis::dds {

namespace {

struct CertFree {
  void operator()(X509* x) const { X509_free(x); }
};
using Cert = std::unique_ptr<X509, CertFree>;

StatusOr<Cert> Parse(const std::string& pem) {
  BIO* bio = BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size()));
  Cert cert(PEM_read_bio_X509(bio, nullptr, nullptr, nullptr));
  BIO_free(bio);
  if (!cert) return InvalidArgument("not a PEM certificate");
  return cert;
}

std::string Entry(const X509_NAME* name, int nid) {
  const int at = X509_NAME_get_index_by_NID(name, nid, -1);
  if (at < 0) return "";
  const ASN1_STRING* data = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, at));
  return std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(data)),
                     ASN1_STRING_length(data));
}

long long MtimeNs(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return -1;
  return static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
}

}  // namespace

StatusOr<std::array<uint8_t, 6>> PrefixStartOf(const std::string& cert_pem) {
  CLRVIS_ASSIGN_OR_RETURN(Cert cert, Parse(cert_pem));
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (X509_NAME_digest(X509_get_subject_name(cert.get()), EVP_sha256(), md, &length) != 1 ||
      length != 32) {
    return Internal("cannot hash a certificate's subject");
  }
  // as Fast DDS's PKI-DH plugin derives a participant's GUID prefix: a 1 bit, then 47 bits of
  // the subject's SHA-256
  return std::array<uint8_t, 6>{
      static_cast<uint8_t>(0x80 | (md[0] >> 1)),     static_cast<uint8_t>(md[0] << 7 | md[1] >> 1),
      static_cast<uint8_t>(md[1] << 7 | md[2] >> 1), static_cast<uint8_t>(md[2] << 7 | md[3] >> 1),
      static_cast<uint8_t>(md[3] << 7 | md[4] >> 1), static_cast<uint8_t>(md[4] << 7 | md[5] >> 1)};
}

StatusOr<KnownIdentity> IdentityOfCertificate(const std::string& cert_pem) {
  CLRVIS_ASSIGN_OR_RETURN(Cert cert, Parse(cert_pem));
  const X509_NAME* name = X509_get_subject_name(cert.get());
  KnownIdentity id;
  id.name = Entry(name, NID_commonName);
  id.role = Entry(name, NID_organizationalUnitName);
  id.organization = Entry(name, NID_organizationName);
  BIO* bio = BIO_new(BIO_s_mem());
  X509_NAME_print_ex(bio, name, 0, XN_FLAG_RFC2253);
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(bio, &mem);
  if (mem != nullptr) id.subject.assign(mem->data, mem->length);
  BIO_free(bio);
  return id;
}

Status VerifyIssuedBy(const std::string& cert_pem, const std::string& ca_pem,
                      const std::string& crl_pem) {
  CLRVIS_ASSIGN_OR_RETURN(Cert ca, Parse(ca_pem));
  CLRVIS_ASSIGN_OR_RETURN(Cert cert, Parse(cert_pem));
  X509_STORE* store = X509_STORE_new();
  X509_STORE_add_cert(store, ca.get());
  if (!crl_pem.empty()) {
    BIO* bio = BIO_new_mem_buf(crl_pem.data(), static_cast<int>(crl_pem.size()));
    X509_CRL* crl = PEM_read_bio_X509_CRL(bio, nullptr, nullptr, nullptr);
    BIO_free(bio);
    if (crl == nullptr) {
      X509_STORE_free(store);
      return InvalidArgument("not a PEM certificate revocation list");
    }
    X509_STORE_add_crl(store, crl);
    X509_CRL_free(crl);
    X509_STORE_set_flags(store, X509_V_FLAG_CRL_CHECK);
  }
  X509_STORE_CTX* ctx = X509_STORE_CTX_new();
  X509_STORE_CTX_init(ctx, store, cert.get(), nullptr);
  const bool ok = X509_verify_cert(ctx) == 1;
  const int error = X509_STORE_CTX_get_error(ctx);
  X509_STORE_CTX_free(ctx);
  X509_STORE_free(store);
  if (!ok) return FailedPrecondition(X509_verify_cert_error_string(error));
  return Status::Ok();
}

IdentityRoster::IdentityRoster(std::string dir) : dir_(std::move(dir)) {
  std::lock_guard<std::mutex> lock(mutex_);
  Read();
}

size_t IdentityRoster::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return by_prefix_.size();
}

bool IdentityRoster::Find(const GuidPrefix& prefix, KnownIdentity* found) {
  std::array<uint8_t, 6> start;
  std::copy(prefix.begin(), prefix.begin() + 6, start.begin());
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = by_prefix_.find(start);
  if (it == by_prefix_.end() && MtimeNs(dir_ + "/identities") != read_mtime_ns_) {
    Read();
    it = by_prefix_.find(start);
  }
  if (it == by_prefix_.end()) return false;
  *found = it->second;
  return true;
}

void IdentityRoster::Read() {
  read_mtime_ns_ = MtimeNs(dir_ + "/identities");
  by_prefix_.clear();
  const KeystoreFiles top = KeystoreFilesOf(dir_, "");
  const auto ca = ReadFileUpTo(top.identity_ca, 1 << 20);
  if (!ca.ok()) return;
  const auto crl_text = ReadFileUpTo(top.crl, 16 << 20);
  const std::string crl = crl_text.ok() ? *crl_text : std::string();
  std::vector<std::string> names;
  if (DIR* d = ::opendir((dir_ + "/identities").c_str()); d != nullptr) {
    while (const dirent* e = ::readdir(d)) {
      if (IsIdentityName(e->d_name)) names.push_back(e->d_name);
    }
    ::closedir(d);
  }
  for (const std::string& name : names) {
    const auto pem = ReadFileUpTo(KeystoreFilesOf(dir_, name).cert, 1 << 20);
    if (!pem.ok()) continue;
    if (!VerifyIssuedBy(*pem, *ca, crl).ok()) continue;
    auto id = IdentityOfCertificate(*pem);
    auto start = PrefixStartOf(*pem);
    if (!id.ok() || !start.ok() || id->name != name) continue;
    by_prefix_[*start] = *id;
  }
}

}  // namespace clrvis::dds
