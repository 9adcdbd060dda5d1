// `clrvis security init DIR [--days N]`: a keystore for DDS Security (deploy/keystore.h);
// `clrvis security export DIR --identity actor --out OUT`: the part of it one host needs.
#include <cstdio>

#include "core/dds/roles.h"
#include "core/dds/security.h"
#include "deploy/cli.h"
#include "deploy/keystore.h"

namespace clrvis::cli {
namespace {

struct SecurityArgs {
  KeystoreOptions init;
  std::string dir, out;
  std::vector<std::string> identities;
};

int Init(const SecurityArgs& args) {
  auto ca = InitKeystore(args.init);
  if (!ca.ok()) return Fail("security init", ca.status(), 2);
  std::printf(
      "security: keystore %s made, CA '%s', valid %d days\n"
      "security: identities: %s\n"
      "security: a run uses it with `security: {keystore: %s}` in its config (or --keystore);\n"
      "security: a host of actors needs only `clrvis security export %s --identity actor --out "
      "DIR` (never ca.key.pem)\n",
      args.init.dir.c_str(), ca->c_str(), args.init.days, dds::RoleNames().c_str(),
      args.init.dir.c_str(), args.init.dir.c_str());
  return 0;
}

int Export(const SecurityArgs& args) {
  if (Status s = ExportKeystore(args.dir, args.identities, args.out); !s.ok()) {
    return Fail("security export", s, 2);
  }
  std::string names;
  for (const std::string& i : args.identities) names += (names.empty() ? "" : ", ") + i;
  std::printf("security: %s holds the CA certificate, the governance and identities %s\n",
              args.out.c_str(), names.c_str());
  return 0;
}

}  // namespace

void AddSecurityCommand(CLI::App* app) {
  auto args = std::make_shared<SecurityArgs>();
  auto* security =
      app->add_subcommand("security", "DDS Security keystores: only a run's own nodes can join it");
  security->require_subcommand(1);
  auto* init = security->add_subcommand(
      "init", "Make a keystore: a CA, an identity per role (" + dds::RoleNames() +
                  "), and the governance and permissions documents signed by the CA");
  init->add_option("dir", args->init.dir, "the keystore's folder (new)")->required();
  init->add_option("--days", args->init.days, "validity of certificates and permissions")
      ->capture_default_str();
  init->callback([args] { ExitCode() = Init(*args); });
  auto* exp = security->add_subcommand(
      "export", "Copy what a host of some roles needs (no CA key) into a new folder");
  exp->add_option("dir", args->dir, "the keystore")->required()->check(CLI::ExistingDirectory);
  exp->add_option("--identity", args->identities, "identities to take (e.g. actor)")
      ->required()
      ->delimiter(',');
  exp->add_option("--out", args->out, "the new folder")->required();
  exp->callback([args] { ExitCode() = Export(*args); });
}

}  // namespace clrvis::cli
