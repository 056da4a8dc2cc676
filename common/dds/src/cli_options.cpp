#include "teleop/dds/cli_options.hpp"

#include <utility>

#include "teleop/dds/default_profiles_path.hpp"

namespace teleop::dds {

void AddCliOptions(CLI::App& app, CliOptions& options, std::string_view identity) {
  app.add_option("--profile", options.profile,
                 "DDS participant profile: loopback (this host only, no security), lan (DDS "
                 "Security), PROFILE-insecure (without it, with a warning)")
      ->capture_default_str();
  app.add_option("--profiles-file", options.profiles_file,
                 "DDS profiles file (default: deploy/dds/teleop_profiles.xml of the source "
                 "tree, or the installed copy)");
  app.add_option("--domain", options.domain_id, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--interface", options.interface_address,
                 "IPv4 address of this host's interface for DDS (replaces the profile's "
                 "whitelist)");
  app.add_option("--peer", options.peers,
                 "IPv4 address of another host (repeatable; replaces the profile's initial "
                 "peers)");
  app.add_option("--discovery-server", options.discovery_server,
                 "Fast DDS discovery server [PREFIX@]IP[:PORT] (port 11811 by default; for the "
                 "discovery-client-insecure profile)");
  app.add_option("--security-dir", options.security_dir,
                 "this participant's DDS Security credentials folder, for a secured profile "
                 "(default: TELEOP_SECURITY_DIR, else <sysconfdir>/teleop/security/" +
                     std::string{identity} + ")");
  app.add_option("--partition", options.partition,
                 "DDS partition of every writer and reader, e.g. vehicle_1 ('*' reads all; "
                 "default: TELEOP_DDS_PARTITION, else the default partition)");
}

ParticipantOptions ToParticipantOptions(const CliOptions& options, std::string name,
                                        std::string_view identity) {
  ParticipantOptions participant;
  if (!options.profiles_file.empty()) participant.profiles_file = options.profiles_file;
  participant.profile = options.profile;
  participant.domain_id = options.domain_id;
  participant.name = std::move(name);
  participant.interface_address = options.interface_address;
  participant.initial_peers = options.peers;
  participant.discovery_server = options.discovery_server;
  participant.security_dir = options.security_dir.empty()
                                 ? DefaultSecurityDir("teleop-" + std::string{identity})
                                 : std::filesystem::path{options.security_dir};
  participant.partition = options.partition;
  return participant;
}

}  // namespace teleop::dds
