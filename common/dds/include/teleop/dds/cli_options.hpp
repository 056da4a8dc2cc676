#pragma once
/// @file
/// The DDS options of every teleop binary that joins the domain (teleop-master drive,
/// teleop-estop, teleop-slave, teleop-spy, teleop-view), declared once for CLI11: one
/// spelling, one help text, one conversion to ParticipantOptions.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "teleop/dds/participant.hpp"

namespace teleop::dds {

struct CliOptions {
  std::string profile = "loopback";
  std::string profiles_file;  ///< empty: DefaultProfilesPath()
  std::uint32_t domain_id = kDefaultDomainId;
  std::string interface_address;
  std::vector<std::string> peers;
  std::string discovery_server;
  std::string security_dir;  ///< empty: the identity's default folder
  std::string partition = DefaultPartition();
};

/// Adds --profile, --profiles-file, --domain, --interface, --peer,
/// --discovery-server, --security-dir and --partition to `app`. `identity` is the role whose
/// credentials folder is the default ("master", "slave", "estop", "spy").
void AddCliOptions(CLI::App& app, CliOptions& options, std::string_view identity);

/// The participant of `options`, named `name` (what an unsecured domain shows). Without
/// --security-dir its credentials are `identity`'s default folder (DefaultSecurityDir).
[[nodiscard]] ParticipantOptions ToParticipantOptions(const CliOptions& options,
                                                      std::string name,
                                                      std::string_view identity);

}  // namespace teleop::dds
