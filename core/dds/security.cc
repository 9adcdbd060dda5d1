#include "core/dds/security.h"

#include <sys/stat.h>
#include <unistd.h>

#include <vector>

#include "core/dds/roles.h"

namespace clrvis::dds {

KeystoreFiles KeystoreFilesOf(const std::string& dir, const std::string& identity) {
  KeystoreFiles f;
  f.ca_cert = dir + "/ca.cert.pem";
  f.ca_key = dir + "/ca.key.pem";
  f.governance = dir + "/governance.p7s";
  f.identity_dir = dir + "/identities/" + identity;
  f.cert = f.identity_dir + "/cert.pem";
  f.key = f.identity_dir + "/key.pem";
  f.permissions = f.identity_dir + "/permissions.p7s";
  return f;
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

}  // namespace

Status CheckKeystore(const std::string& dir, const std::string& identity) {
  if (FindRole(identity) == nullptr) {
    return InvalidArgument("'" + identity + "' is not an identity of a keystore (one of " +
                           RoleNames() + ")");
  }
  const KeystoreFiles f = KeystoreFilesOf(dir, identity);
  CLRVIS_RETURN_IF_ERROR(CheckReadable(f.ca_cert, "CA certificate"));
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

std::vector<std::pair<std::string, std::string>> SecurityProperties(const std::string& dir,
                                                                    const std::string& identity) {
  const KeystoreFiles f = KeystoreFilesOf(dir, identity);
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", "file://" + f.ca_cert},
      {auth + "identity_certificate", "file://" + f.cert},
      {auth + "private_key", "file://" + f.key},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", "file://" + f.ca_cert},
      {access + "governance", "file://" + f.governance},
      {access + "permissions", "file://" + f.permissions},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace clrvis::dds
