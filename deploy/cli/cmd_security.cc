// `clrvis security init DIR [--ca CADIR] [--days N]`: a keystore for DDS Security and its
// offline CA folder (deploy/security/keystore.h); `security add|revoke|renew DIR NAME`: one
// identity; `security export DIR --identity NAME,... --out OUT`: the part of it one host needs;
// `security grant DIR NAME --partition P --out FILE`: NAME's permissions for one run's partition.
#include <cstdio>

#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "core/files.h"
#include "deploy/cli/cli.h"
#include "deploy/security/keystore.h"

namespace clrvis::cli {
namespace {

struct SecurityArgs {
  KeystoreOptions init;
  IdentityOptions identity;
  PartitionGrant grant;
  std::string dir, out;
  std::vector<std::string> identities;
};

int Init(const SecurityArgs& args) {
  auto ca = InitKeystore(args.init);
  if (!ca.ok()) return Fail("security init", ca.status(), 2);
  const std::string ca_dir =
      args.init.ca_dir.empty() ? DefaultCaDir(args.init.dir) : args.init.ca_dir;
  std::string names;
  for (const std::string& n : DefaultIdentities()) names += (names.empty() ? "" : ", ") + n;
  std::printf(
      "security: keystore %s made, identity CA '%s'; identities %s, valid %d days\n"
      "security: the CAs' keys are in %s: keep that folder off the nodes' hosts (offline); "
      "`security add|revoke|renew` need it\n"
      "security: a run uses the keystore with `security: {keystore: %s}` in its config (or "
      "--keystore);\n"
      "security: a host of actors needs only `clrvis security export %s --identity actor --out "
      "DIR` (better: one identity per host, `security add %s actor-HOST --role actor`)\n",
      args.init.dir.c_str(), ca->c_str(), names.c_str(), args.init.days, ca_dir.c_str(),
      args.init.dir.c_str(), args.init.dir.c_str(), args.init.dir.c_str());
  return 0;
}

int Add(const SecurityArgs& args) {
  auto subject = AddIdentity(args.identity);
  if (!subject.ok()) return Fail("security add", subject.status(), 2);
  std::printf("security: identity %s (%s) added to %s, valid %d days\n", args.identity.name.c_str(),
              subject->c_str(), args.identity.dir.c_str(), args.identity.days);
  return 0;
}

int Revoke(const SecurityArgs& args) {
  if (Status s = RevokeIdentity(args.identity); !s.ok()) return Fail("security revoke", s, 2);
  std::printf(
      "security: identity %s revoked: %s/identity_crl.pem lists it; copy that file to every "
      "host's keystore (a node refuses a revoked peer at its next handshake)\n",
      args.identity.name.c_str(), args.identity.dir.c_str());
  return 0;
}

int Renew(const SecurityArgs& args) {
  auto subject = RenewIdentity(args.identity);
  if (!subject.ok()) return Fail("security renew", subject.status(), 2);
  std::printf(
      "security: identity %s (%s) renewed for %d days, its old certificate revoked; copy "
      "identities/%s and identity_crl.pem to the hosts that use them\n",
      args.identity.name.c_str(), subject->c_str(), args.identity.days, args.identity.name.c_str());
  return 0;
}

int Export(const SecurityArgs& args) {
  if (Status s = ExportKeystore(args.dir, args.identities, args.out); !s.ok()) {
    return Fail("security export", s, 2);
  }
  std::string names;
  for (const std::string& i : args.identities) names += (names.empty() ? "" : ", ") + i;
  std::printf(
      "security: %s holds the CAs' certificates, the CRL, the governance, every identity's "
      "certificate, and the keys of %s\n",
      args.out.c_str(), names.c_str());
  return 0;
}

int Grant(const SecurityArgs& args) {
  auto signed_text = GrantPartition(args.grant);
  if (!signed_text.ok()) return Fail("security grant", signed_text.status(), 2);
  Status s = WriteNewFile(args.out, *signed_text, 0600);
  if (s.ok()) s = SyncParentDirectory(args.out);
  if (!s.ok()) return Fail("security grant", s, 2);
  std::printf(
      "security: %s holds %s's permissions for partition %s only; its node joins the run with "
      "--permissions %s\n",
      args.out.c_str(), args.grant.name.c_str(), args.grant.partition.c_str(), args.out.c_str());
  return 0;
}

void AddIdentityOptions(CLI::App* cmd, IdentityOptions* o, bool with_days) {
  cmd->add_option("dir", o->dir, "the keystore")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("name", o->name, "the identity (e.g. actor-host3)")->required();
  cmd->add_option("--ca", o->ca_dir, "the keystore's offline CA folder (default: DIR.ca)");
  if (with_days) {
    cmd->add_option("--days", o->days, "validity of the certificate and permissions")
        ->capture_default_str();
  }
}

}  // namespace

void AddSecurityCommand(CLI::App* app) {
  auto args = std::make_shared<SecurityArgs>();
  auto* security =
      app->add_subcommand("security", "DDS Security keystores: only a run's own nodes can join it");
  security->require_subcommand(1);
  auto* init = security->add_subcommand(
      "init",
      "Make a keystore: an identity CA and a permissions CA (their keys in an offline folder), "
      "an identity per node role, and the signed governance and permissions");
  init->add_option("dir", args->init.dir, "the keystore's folder (new)")->required();
  init->add_option("--ca", args->init.ca_dir, "the CAs' offline folder (new; default: DIR.ca)");
  init->add_option("--days", args->init.days, "validity of the identities and their permissions")
      ->capture_default_str();
  init->add_option("--ca-days", args->init.ca_days, "validity of the CAs")->capture_default_str();
  init->add_flag("--per-run-only", args->init.per_run_only,
                 "identities whose standing permissions join no run: each run grants its own "
                 "(clrvis run --permissions-ca, security grant)");
  init->callback([args] { ExitCode() = Init(*args); });

  auto* add = security->add_subcommand(
      "add", "Issue an identity of a role, for one host or node (e.g. actor-host3 --role actor)");
  AddIdentityOptions(add, &args->identity, true);
  add->add_option("--role", args->identity.role, "its role: one of " + dds::RoleNames())
      ->required();
  add->add_flag("--per-run-only", args->identity.per_run_only,
                "its standing permissions join no run: a stolen copy of its files is useless "
                "without a run's grant (security grant ... --partition P)");
  add->callback([args] { ExitCode() = Add(*args); });
  auto* revoke = security->add_subcommand(
      "revoke",
      "Revoke an identity (a lost host's key): every node that has the new CRL refuses it");
  AddIdentityOptions(revoke, &args->identity, false);
  revoke->callback([args] { ExitCode() = Revoke(*args); });
  auto* renew = security->add_subcommand(
      "renew", "Issue an identity again with a new key and validity, revoking the old one");
  AddIdentityOptions(renew, &args->identity, true);
  renew->callback([args] { ExitCode() = Renew(*args); });

  auto* exp = security->add_subcommand(
      "export", "Copy what a host of some identities needs (no CA key) into a new folder");
  exp->add_option("dir", args->dir, "the keystore")->required()->check(CLI::ExistingDirectory);
  exp->add_option("--identity", args->identities, "identities to take (e.g. actor)")
      ->required()
      ->delimiter(',');
  exp->add_option("--out", args->out, "the new folder")->required();
  exp->callback([args] { ExitCode() = Export(*args); });

  auto* grant = security->add_subcommand(
      "grant",
      "Sign an identity's permissions for one run's partition only (for a node on another host "
      "of a run started with --permissions-ca)");
  grant->add_option("dir", args->grant.dir, "the keystore")
      ->required()
      ->check(CLI::ExistingDirectory);
  grant->add_option("name", args->grant.name, "the identity (e.g. actor-host3)")->required();
  grant
      ->add_option("--partition", args->grant.partition, "the run's partition (clrvis run says it)")
      ->required();
  grant->add_option("--ca", args->grant.ca_dir,
                    "the keystore's CA folder, or one with its permissions CA (default: DIR.ca)");
  grant->add_option("--out", args->out, "the signed permissions' file (new)")->required();
  grant->callback([args] { ExitCode() = Grant(*args); });
}

}  // namespace clrvis::cli
