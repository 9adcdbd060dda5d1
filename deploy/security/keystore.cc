#include "deploy/security/keystore.h"

#include <dirent.h>
#include <fcntl.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "core/files.h"
#include "deploy/security/pki.h"
#include "deploy/security/security_documents.h"

namespace clrvis::cli {

CaFiles CaFilesOf(const std::string& ca_dir) {
  return {ca_dir + "/identity_ca.cert.pem", ca_dir + "/identity_ca.key.pem",
          ca_dir + "/permissions_ca.cert.pem", ca_dir + "/permissions_ca.key.pem",
          ca_dir + "/identity_crl.pem"};
}

std::string DefaultCaDir(const std::string& dir) {
  std::string d = Absolute(dir);
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  return d + ".ca";
}

std::vector<std::string> DefaultIdentities() {
  return {"learner", "embedder", "labeler", "actor", "launcher"};
}

namespace {

constexpr size_t kMaxPem = 1 << 20;
// an hour of slack for clocks of other hosts that run a little behind
constexpr std::time_t kClockSlack = 3600;

StatusOr<std::string> Read(const std::string& path) { return ReadFileUpTo(path, kMaxPem); }

StatusOr<pki::KeyAndCertificate> ReadPair(const std::string& key, const std::string& cert) {
  auto key_pem = Read(key);
  if (!key_pem.ok()) {
    return NotFound("cannot read the CA key '" + key +
                    "': name the keystore's CA folder with --ca (made by `security init`)");
  }
  CLRVIS_ASSIGN_OR_RETURN(std::string cert_pem, Read(cert));
  return pki::KeyAndCertificate{std::move(*key_pem), std::move(cert_pem)};
}

struct Cas {
  pki::KeyAndCertificate identity, permissions;
  std::string organization;
  std::time_t not_after = 0;  // of the identity CA: the CRL's next update
};

// The CA `what` ("identity", "permissions") of `ca_dir`: its key and certificate, checked to be
// the one the keystore `dir` trusts (its copy `trusted` of the certificate)
StatusOr<pki::KeyAndCertificate> ReadTrustedCa(const std::string& dir, const std::string& ca_dir,
                                               const char* what, const std::string& key,
                                               const std::string& cert,
                                               const std::string& trusted) {
  CLRVIS_ASSIGN_OR_RETURN(pki::KeyAndCertificate ca, ReadPair(key, cert));
  auto in_keystore = Read(trusted);
  if (!in_keystore.ok()) return NotFound("'" + dir + "' is not a keystore (no '" + trusted + "')");
  if (*in_keystore != ca.cert_pem) {
    return FailedPrecondition("the CA folder '" + ca_dir + "' is not the keystore '" + dir +
                              "''s (its " + what + " CA differs: '" + cert + "' is not '" +
                              trusted + "')");
  }
  return ca;
}

StatusOr<pki::KeyAndCertificate> ReadPermissionsCa(const std::string& dir,
                                                   const std::string& ca_dir) {
  const CaFiles ca = CaFilesOf(ca_dir);
  return ReadTrustedCa(dir, ca_dir, "permissions", ca.permissions_key, ca.permissions_cert,
                       dds::KeystoreFilesOf(dir, "").permissions_ca);
}

// The two CAs of `ca_dir`, checked to be the ones the keystore `dir` trusts
StatusOr<Cas> ReadCas(const std::string& dir, const std::string& ca_dir) {
  const CaFiles ca = CaFilesOf(ca_dir);
  Cas cas;
  CLRVIS_ASSIGN_OR_RETURN(cas.identity,
                          ReadTrustedCa(dir, ca_dir, "identity", ca.identity_key, ca.identity_cert,
                                        dds::KeystoreFilesOf(dir, "").identity_ca));
  CLRVIS_ASSIGN_OR_RETURN(cas.permissions, ReadPermissionsCa(dir, ca_dir));
  CLRVIS_ASSIGN_OR_RETURN(const pki::CertificateFacts facts, pki::FactsOf(cas.identity.cert_pem));
  cas.organization = facts.parts.organization;
  cas.not_after = facts.not_after;
  return cas;
}

Status CheckDays(const char* option, int days) {
  if (days < 1 || days > 36500) {
    return InvalidArgument(std::string(option) + ": expected 1..36500 days, got " +
                           std::to_string(days));
  }
  return Status::Ok();
}

pki::Validity ValidFor(int days) {
  const std::time_t now = std::time(nullptr);
  return {now - kClockSlack, now + static_cast<std::time_t>(days) * 86400};
}

// NAME of ROLE made in `folder` (new): key, certificate, permissions (the XML and the signed)
StatusOr<std::string> MakeIdentity(const Cas& cas, const std::string& folder,
                                   const std::string& name, const dds::RoleTopics& role, int days,
                                   bool per_run_only) {
  const pki::Validity validity = ValidFor(days);
  CLRVIS_ASSIGN_OR_RETURN(
      const pki::KeyAndCertificate mine,
      pki::NewCertificate({name, role.role, cas.organization}, validity, &cas.identity));
  CLRVIS_ASSIGN_OR_RETURN(const pki::CertificateFacts facts, pki::FactsOf(mine.cert_pem));
  const std::string permissions = PermissionsXml(
      role, facts.subject, pki::IsoTime(validity.not_before), pki::IsoTime(validity.not_after),
      dds::StandingPartitionsOf(role.role, per_run_only));
  CLRVIS_ASSIGN_OR_RETURN(const std::string signed_permissions,
                          pki::SignDocument(permissions, cas.permissions));
  CLRVIS_RETURN_IF_ERROR(MakeNewPrivateFolder(folder));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(folder + "/key.pem", mine.key_pem, 0600));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(folder + "/cert.pem", mine.cert_pem, 0644));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(folder + "/permissions.xml", permissions, 0644));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(folder + "/permissions.p7s", signed_permissions, 0644));
  CLRVIS_RETURN_IF_ERROR(SyncParentDirectory(folder + "/key.pem"));
  return facts.subject;
}

// A folder appears complete or not at all: made as a hidden sibling, then renamed into place
Status RenameNew(const std::string& from, const std::string& to) {
  if (PathExists(to)) return AlreadyExists("'" + to + "' exists (it is never overwritten)");
  if (::rename(from.c_str(), to.c_str()) != 0) {
    return IoError("cannot rename '" + from + "' to '" + to + "': " + std::strerror(errno));
  }
  return SyncParentDirectory(to);
}

Status CheckNewIdentity(const IdentityOptions& o, const dds::RoleTopics** role) {
  if (!dds::IsIdentityName(o.name)) {
    return InvalidArgument("'" + o.name +
                           "' is not an identity's name (1-64 of a-z, 0-9, '.', '_', '-', "
                           "starting with a letter or digit)");
  }
  *role = dds::FindRole(o.role);
  if (*role == nullptr) {
    return InvalidArgument("--role: '" + o.role + "' is not a role (one of " + dds::RoleNames() +
                           ")");
  }
  if (o.per_run_only && (o.role == "replayer" || o.role == "recorder")) {
    return InvalidArgument("--per-run-only: a " + o.role +
                           "'s partitions are the capture partitions, never a run's");
  }
  return CheckDays("--days", o.days);
}

// A half-made identity an interrupted command left behind: said, never removed for the user
Status CheckNoStaging(const std::string& staging) {
  if (!PathExists(staging)) return Status::Ok();
  return FailedPrecondition("'" + staging +
                            "' is a half-made identity of an interrupted command: remove it, "
                            "then run the command again");
}

// the CA folder named, else the keystore's default
std::string CaDirOf(const std::string& dir, const std::string& ca_dir) {
  return ca_dir.empty() ? DefaultCaDir(dir) : Absolute(ca_dir);
}
std::string CaDirOf(const IdentityOptions& o) { return CaDirOf(o.dir, o.ca_dir); }

// The new CRL of `cas` revoking what `ca_dir`'s revokes and `serial`, written to the CA folder
// and then into the keystore (each replaced atomically)
Status Revoke(const Cas& cas, const std::string& ca_dir, const std::string& dir,
              const std::string& serial) {
  const CaFiles ca = CaFilesOf(ca_dir);
  CLRVIS_ASSIGN_OR_RETURN(const std::string old_crl, Read(ca.crl));
  CLRVIS_ASSIGN_OR_RETURN(std::vector<std::string> serials, pki::RevokedSerials(old_crl));
  serials.push_back(serial);
  CLRVIS_ASSIGN_OR_RETURN(
      const std::string crl,
      pki::NewCrl(cas.identity, serials, {std::time(nullptr) - kClockSlack, cas.not_after}));
  CLRVIS_RETURN_IF_ERROR(ReplaceFile(ca.crl, crl));
  return ReplaceFile(dds::KeystoreFilesOf(dir, "").crl, crl);
}

}  // namespace

StatusOr<std::string> InitKeystore(const KeystoreOptions& options) {
  CLRVIS_RETURN_IF_ERROR(CheckDays("--days", options.days));
  CLRVIS_RETURN_IF_ERROR(CheckDays("--ca-days", options.ca_days));
  const std::string dir = Absolute(options.dir);
  const std::string ca_dir = options.ca_dir.empty() ? DefaultCaDir(dir) : Absolute(options.ca_dir);
  if (ca_dir == dir || ca_dir.rfind(dir + "/", 0) == 0) {
    return InvalidArgument("the CA folder '" + ca_dir + "' must not be in the keystore '" + dir +
                           "': the nodes' hosts get the keystore, never the CAs' keys");
  }
  for (const std::string& d : {dir, ca_dir}) {
    if (PathExists(d)) return AlreadyExists("'" + d + "' exists (a keystore is never overwritten)");
  }
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(ParentFolder(dir)));
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(ParentFolder(ca_dir)));
  CLRVIS_RETURN_IF_ERROR(MakeNewPrivateFolder(ca_dir));
  CLRVIS_RETURN_IF_ERROR(MakeNewPrivateFolder(dir));
  CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(dir + "/identities"));

  unsigned char tag[4];
  if (RAND_bytes(tag, sizeof(tag)) != 1) return Internal("no random keystore id");
  char id[16];
  std::snprintf(id, sizeof(id), "%02x%02x%02x%02x", tag[0], tag[1], tag[2], tag[3]);
  Cas cas;
  cas.organization = std::string("CLRVis keystore ") + id;
  const pki::Validity validity = ValidFor(options.ca_days);
  cas.not_after = validity.not_after;
  CLRVIS_ASSIGN_OR_RETURN(
      cas.identity,
      pki::NewCertificate({"CLRVis identity CA", "", cas.organization}, validity, nullptr));
  CLRVIS_ASSIGN_OR_RETURN(
      cas.permissions,
      pki::NewCertificate({"CLRVis permissions CA", "", cas.organization}, validity, nullptr));
  CLRVIS_ASSIGN_OR_RETURN(const std::string crl, pki::NewCrl(cas.identity, {}, validity));
  const CaFiles ca = CaFilesOf(ca_dir);
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(ca.identity_key, cas.identity.key_pem, 0600));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(ca.identity_cert, cas.identity.cert_pem, 0644));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(ca.permissions_key, cas.permissions.key_pem, 0600));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(ca.permissions_cert, cas.permissions.cert_pem, 0644));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(ca.crl, crl, 0644));
  CLRVIS_RETURN_IF_ERROR(SyncParentDirectory(ca.crl));

  const dds::KeystoreFiles top = dds::KeystoreFilesOf(dir, "");
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(top.identity_ca, cas.identity.cert_pem, 0644));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(top.permissions_ca, cas.permissions.cert_pem, 0644));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(top.crl, crl, 0644));
  const std::string governance = GovernanceXml();
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(dir + "/governance.xml", governance, 0644));
  CLRVIS_ASSIGN_OR_RETURN(const std::string signed_governance,
                          pki::SignDocument(governance, cas.permissions));
  CLRVIS_RETURN_IF_ERROR(WriteNewFile(top.governance, signed_governance, 0644));
  for (const std::string& name : DefaultIdentities()) {
    const bool per_run_only = options.per_run_only && name != "recorder" && name != "replayer";
    CLRVIS_RETURN_IF_ERROR(MakeIdentity(cas, dds::KeystoreFilesOf(dir, name).identity_dir, name,
                                        *dds::FindRole(name), options.days, per_run_only)
                               .status());
  }
  CLRVIS_RETURN_IF_ERROR(SyncParentDirectory(top.identity_ca));
  CLRVIS_ASSIGN_OR_RETURN(const pki::CertificateFacts facts, pki::FactsOf(cas.identity.cert_pem));
  return facts.subject;
}

StatusOr<std::string> AddIdentity(const IdentityOptions& o) {
  const dds::RoleTopics* role = nullptr;
  CLRVIS_RETURN_IF_ERROR(CheckNewIdentity(o, &role));
  const std::string dir = Absolute(o.dir);
  CLRVIS_ASSIGN_OR_RETURN(const Cas cas, ReadCas(dir, CaDirOf(o)));
  const std::string folder = dds::KeystoreFilesOf(dir, o.name).identity_dir;
  if (PathExists(folder)) {
    return AlreadyExists("the keystore has an identity '" + o.name + "' ('" + folder +
                         "'): revoke it first, or renew it");
  }
  const std::string staging = dir + "/identities/.new." + o.name;
  CLRVIS_RETURN_IF_ERROR(CheckNoStaging(staging));
  CLRVIS_ASSIGN_OR_RETURN(const std::string subject,
                          MakeIdentity(cas, staging, o.name, *role, o.days, o.per_run_only));
  CLRVIS_RETURN_IF_ERROR(RenameNew(staging, folder));
  return subject;
}

Status RevokeIdentity(const IdentityOptions& o) {
  const std::string dir = Absolute(o.dir);
  if (!dds::IsIdentityName(o.name))
    return InvalidArgument("'" + o.name + "' is no identity's name");
  const dds::KeystoreFiles f = dds::KeystoreFilesOf(dir, o.name);
  auto cert = Read(f.cert);
  if (!cert.ok()) return NotFound("the keystore '" + dir + "' has no identity '" + o.name + "'");
  CLRVIS_ASSIGN_OR_RETURN(const Cas cas, ReadCas(dir, CaDirOf(o)));
  CLRVIS_ASSIGN_OR_RETURN(const pki::CertificateFacts facts, pki::FactsOf(*cert));
  CLRVIS_RETURN_IF_ERROR(Revoke(cas, CaDirOf(o), dir, facts.serial_hex));
  CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(dir + "/revoked"));
  return RenameNew(f.identity_dir, dir + "/revoked/" + o.name + "." + facts.serial_hex);
}

StatusOr<std::string> RenewIdentity(const IdentityOptions& o) {
  const std::string dir = Absolute(o.dir);
  if (!dds::IsIdentityName(o.name))
    return InvalidArgument("'" + o.name + "' is no identity's name");
  CLRVIS_ASSIGN_OR_RETURN(const std::string role, dds::RoleOfIdentity(dir, o.name));
  IdentityOptions renewed = o;
  renewed.role = role;
  CLRVIS_ASSIGN_OR_RETURN(renewed.per_run_only,
                          dds::GrantsPerRunOnly(dds::KeystoreFilesOf(dir, o.name).permissions));
  const dds::RoleTopics* topics = nullptr;
  CLRVIS_RETURN_IF_ERROR(CheckNewIdentity(renewed, &topics));
  CLRVIS_ASSIGN_OR_RETURN(const Cas cas, ReadCas(dir, CaDirOf(o)));
  // the new identity first, beside the old; then the old revoked and the new put in its place
  const std::string staging = dir + "/identities/.new." + o.name;
  CLRVIS_RETURN_IF_ERROR(CheckNoStaging(staging));
  CLRVIS_ASSIGN_OR_RETURN(const std::string subject, MakeIdentity(cas, staging, o.name, *topics,
                                                                  o.days, renewed.per_run_only));
  CLRVIS_RETURN_IF_ERROR(RevokeIdentity(o));
  CLRVIS_RETURN_IF_ERROR(RenameNew(staging, dds::KeystoreFilesOf(dir, o.name).identity_dir));
  return subject;
}

StatusOr<std::string> GrantPartition(const PartitionGrant& g) {
  const std::string dir = Absolute(g.dir);
  if (!dds::IsIdentityName(g.name))
    return InvalidArgument("'" + g.name + "' is no identity's name");
  if (g.partition.empty() || g.partition.find_first_of("*?[]\\") != std::string::npos) {
    return InvalidArgument("--partition: expected one partition's name (no pattern), got '" +
                           g.partition + "'");
  }
  if (dds::IsCapturePartition(g.partition) || g.partition == dds::kNoRunPartition) {
    return InvalidArgument("'" + g.partition + "' is a capture partition (" +
                           dds::kCapturePartitionPrefix + "*) or the one of no run (" +
                           dds::kNoRunPartition + "): a run's partition is never one");
  }
  auto cert = Read(dds::KeystoreFilesOf(dir, g.name).cert);
  if (!cert.ok()) return NotFound("the keystore '" + dir + "' has no identity '" + g.name + "'");
  CLRVIS_ASSIGN_OR_RETURN(const pki::CertificateFacts facts, pki::FactsOf(*cert));
  const dds::RoleTopics* role = dds::FindRole(facts.parts.unit);
  if (role == nullptr || role->role == "replayer" || role->role == "recorder") {
    return InvalidArgument("identity '" + g.name + "' is a " + facts.parts.unit +
                           "'s: a run's partition is granted to a run's nodes and launcher only");
  }
  CLRVIS_ASSIGN_OR_RETURN(const pki::KeyAndCertificate signer,
                          ReadPermissionsCa(dir, CaDirOf(g.dir, g.ca_dir)));
  const std::time_t now = std::time(nullptr);
  if (facts.not_after <= now) {
    return FailedPrecondition("identity '" + g.name + "''s certificate has expired: renew it");
  }
  const std::string permissions =
      PermissionsXml(*role, facts.subject, pki::IsoTime(now - kClockSlack),
                     pki::IsoTime(facts.not_after), {g.partition});
  return pki::SignDocument(permissions, signer);
}

Status ExportKeystore(const std::string& dir, const std::vector<std::string>& identities,
                      const std::string& out) {
  if (identities.empty()) return InvalidArgument("name at least one identity to export");
  for (const std::string& identity : identities) {
    CLRVIS_RETURN_IF_ERROR(dds::CheckKeystore(dir, identity));
  }
  if (PathExists(out)) return AlreadyExists("'" + out + "' exists: export into a new folder");
  CLRVIS_RETURN_IF_ERROR(MakeDirectories(ParentFolder(Absolute(out))));
  CLRVIS_RETURN_IF_ERROR(MakeNewPrivateFolder(out));
  CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(out + "/identities"));
  auto copy = [](const std::string& from, const std::string& to, mode_t mode) -> Status {
    CLRVIS_ASSIGN_OR_RETURN(const std::string text, Read(from));
    return WriteNewFile(to, text, mode);
  };
  const dds::KeystoreFiles from_top = dds::KeystoreFilesOf(dir, "");
  const dds::KeystoreFiles to_top = dds::KeystoreFilesOf(out, "");
  CLRVIS_RETURN_IF_ERROR(copy(from_top.identity_ca, to_top.identity_ca, 0644));
  CLRVIS_RETURN_IF_ERROR(copy(from_top.permissions_ca, to_top.permissions_ca, 0644));
  CLRVIS_RETURN_IF_ERROR(copy(from_top.crl, to_top.crl, 0644));
  CLRVIS_RETURN_IF_ERROR(copy(from_top.governance, to_top.governance, 0644));
  // every identity's certificate: who each peer is
  std::vector<std::string> all;
  if (DIR* d = ::opendir((dir + "/identities").c_str()); d != nullptr) {
    while (const dirent* e = ::readdir(d)) {
      if (dds::IsIdentityName(e->d_name)) all.push_back(e->d_name);
    }
    ::closedir(d);
  }
  for (const std::string& name : all) {
    const dds::KeystoreFiles from = dds::KeystoreFilesOf(dir, name);
    const dds::KeystoreFiles to = dds::KeystoreFilesOf(out, name);
    if (!PathExists(from.cert)) continue;
    CLRVIS_RETURN_IF_ERROR(MakePrivateFolder(to.identity_dir));
    CLRVIS_RETURN_IF_ERROR(copy(from.cert, to.cert, 0644));
  }
  for (const std::string& identity : identities) {
    const dds::KeystoreFiles from = dds::KeystoreFilesOf(dir, identity);
    const dds::KeystoreFiles to = dds::KeystoreFilesOf(out, identity);
    CLRVIS_RETURN_IF_ERROR(copy(from.key, to.key, 0600));
    CLRVIS_RETURN_IF_ERROR(copy(from.permissions, to.permissions, 0644));
  }
  return SyncParentDirectory(to_top.identity_ca);
}

}  // namespace clrvis::cli
