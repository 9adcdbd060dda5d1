#include "core/dds/security.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <vector>

#include "core/dds/identity_roster.h"
#include "core/dds/roles.h"
#include "core/files.h"

namespace clrvis::dds {

KeystoreFiles KeystoreFilesOf(const std::string& dir, const std::string& identity) {
  KeystoreFiles f;
  f.identity_ca = dir + "/identity_ca.cert.pem";
  f.permissions_ca = dir + "/permissions_ca.cert.pem";
  f.crl = dir + "/identity_crl.pem";
  f.governance = dir + "/governance.p7s";
  f.identity_dir = dir + "/identities/" + identity;
  f.cert = f.identity_dir + "/cert.pem";
  f.key = f.identity_dir + "/key.pem";
  f.permissions = f.identity_dir + "/permissions.p7s";
  return f;
}

bool IsIdentityName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
    if (!alnum && (i == 0 || (c != '.' && c != '_' && c != '-'))) return false;
  }
  return true;
}

namespace {

Status CheckReadable(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    return NotFound("the keystore has no " + what + " ('" + path +
                    "'): make one with `clrvis security init DIR`, or copy it from there");
  }
  if (::access(path.c_str(), R_OK) != 0) {
    return FailedPrecondition("cannot read " + what + " '" + path + "'");
  }
  return Status::Ok();
}

// A file at the top of the keystore that holds a private key (a CA's, copied there by mistake):
// its path, or ""
std::string PrivateKeyAtTop(const std::string& dir) {
  std::vector<std::string> files;
  if (DIR* d = ::opendir(dir.c_str()); d != nullptr) {
    while (const dirent* e = ::readdir(d)) files.push_back(dir + "/" + e->d_name);
    ::closedir(d);
  }
  for (const std::string& path : files) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    const auto text = ReadFileUpTo(path, 1 << 20);
    if (text.ok() && text->find("PRIVATE KEY-----") != std::string::npos) return path;
  }
  return "";
}

}  // namespace

Status CheckKeystore(const std::string& dir, const std::string& identity) {
  if (!IsIdentityName(identity)) {
    return InvalidArgument("'" + identity +
                           "' is not an identity's name (1-64 of a-z, 0-9, '.', '_', '-')");
  }
  if (PathExists(dir + "/ca.cert.pem") && !PathExists(dir + "/identity_ca.cert.pem")) {
    return FailedPrecondition(
        "'" + dir +
        "' is a keystore of an older clrvis, whose one CA signed both the certificates and the "
        "permissions (so any node's key could sign itself every topic: CVE-2023-24010): make a "
        "new one with `clrvis security init DIR`");
  }
  if (const std::string key = PrivateKeyAtTop(dir); !key.empty()) {
    return FailedPrecondition("the keystore '" + dir + "' holds a private key ('" + key +
                              "'): a CA's key stays in its offline folder, never with the nodes; "
                              "move it out");
  }
  const KeystoreFiles f = KeystoreFilesOf(dir, identity);
  CLRVIS_RETURN_IF_ERROR(CheckReadable(f.identity_ca, "identity CA certificate"));
  CLRVIS_RETURN_IF_ERROR(CheckReadable(f.permissions_ca, "permissions CA certificate"));
  CLRVIS_RETURN_IF_ERROR(CheckReadable(f.crl, "identity CA's revocation list"));
  CLRVIS_RETURN_IF_ERROR(CheckReadable(f.governance, "signed governance document"));
  CLRVIS_RETURN_IF_ERROR(CheckReadable(f.cert, "certificate of identity '" + identity + "'"));
  CLRVIS_RETURN_IF_ERROR(CheckReadable(f.key, "private key of identity '" + identity + "'"));
  CLRVIS_RETURN_IF_ERROR(
      CheckReadable(f.permissions, "signed permissions of identity '" + identity + "'"));
  struct stat st {};
  ::stat(f.key.c_str(), &st);
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    return FailedPrecondition("the private key '" + f.key +
                              "' can be read by others than its owner: chmod 600 it");
  }
  return Status::Ok();
}

StatusOr<bool> GrantsPerRunOnly(const std::string& path) {
  CLRVIS_ASSIGN_OR_RETURN(const std::string text, ReadFileUpTo(path, 1 << 20));
  // the signed document carries the XML in clear (S/MIME multipart/signed)
  return text.find(std::string("<partition>") + kNoRunPartition + "</partition>") !=
         std::string::npos;
}

StatusOr<std::string> RoleOfIdentity(const std::string& dir, const std::string& identity) {
  const std::string path = KeystoreFilesOf(dir, identity).cert;
  CLRVIS_ASSIGN_OR_RETURN(const std::string pem, ReadFileUpTo(path, 1 << 20));
  auto id = IdentityOfCertificate(pem);
  if (!id.ok()) return InvalidArgument("'" + path + "': " + id.status().message());
  if (id->role.empty()) {
    return InvalidArgument("the certificate '" + path +
                           "' names no role (its subject has no OU): make identities with "
                           "`clrvis security add`");
  }
  return id->role;
}

std::vector<std::pair<std::string, std::string>> SecurityProperties(
    const std::string& dir, const std::string& identity, const std::string& permissions) {
  const KeystoreFiles f = KeystoreFilesOf(dir, identity);
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", "file://" + f.identity_ca},
      {auth + "identity_certificate", "file://" + f.cert},
      {auth + "identity_crl", "file://" + f.crl},
      {auth + "private_key", "file://" + f.key},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", "file://" + f.permissions_ca},
      {access + "governance", "file://" + f.governance},
      {access + "permissions", "file://" + (permissions.empty() ? f.permissions : permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace clrvis::dds
