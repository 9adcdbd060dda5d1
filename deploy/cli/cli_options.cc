// Options shared by subcommands (deploy/cli/cli.h).
#include "deploy/cli/cli.h"

namespace clrvis::cli {

void AddReachOptions(CLI::App* cmd, dds::DdsOverrides* dds, const std::string& identity) {
  cmd->add_option("--domain", dds->domain_id, "DDS domain");
  cmd->add_option("--partition", dds->partition, "DDS partition of the run (clrvis run prints it)");
  cmd->add_option("--peers", dds->peers, "hosts to discover by unicast")->delimiter(',');
  cmd->add_option("--discovery-server", dds->discovery_server, "HOST:PORT of a discovery server");
  cmd->add_option(
      "--keystore", dds->keystore,
      "DDS Security keystore of a secure run (as its '" + identity + "' identity, or --identity)");
  cmd->add_option("--identity", dds->identity,
                  "with --keystore: the identity to authenticate as (its certificate must be a " +
                      identity + "'s; `clrvis security add`)");
  cmd->add_flag("--insecure", dds->insecure, "with --peers and no keystore: allowed");
  cmd->add_option("--run-id", dds->run_id,
                  "only the run with this id (its first line says it): its samples, its nodes");
  cmd->add_flag("--loopback-only", dds->loopback_only,
                "UDP on 127.0.0.1 only (as the nodes of a one-host run)");
}

}  // namespace clrvis::cli
