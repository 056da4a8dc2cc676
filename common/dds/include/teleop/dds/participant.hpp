#pragma once
/// @file
/// A DDS participant created from a named profile of the project's XML profiles file.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "teleop/core/setup_error.hpp"
#include "teleop/dds/default_profiles_path.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
}  // namespace eprosima::fastdds::dds

namespace teleop::dds {

/// Bad DDS setup: missing or broken profiles file, unknown profile, entity creation refused.
/// The second error tier (teleop/core/setup_error.hpp): thrown at startup, caught in main().
class SetupError : public teleop::SetupError {
 public:
  using teleop::SetupError::SetupError;
};

/// The project's default DDS domain: not 0, so that our tests and demos stay apart from
/// anything else that uses DDS with its defaults.
inline constexpr std::uint32_t kDefaultDomainId = 42;

struct ParticipantOptions {
  std::filesystem::path profiles_file = DefaultProfilesPath();
  /// A participant profile of that file: "loopback" (the default: nothing leaves the host,
  /// no security), "lan" or "discovery-client" (both with DDS Security). A name ending in
  /// "-insecure" that the file does not define ("lan-insecure") is that profile without its
  /// security, and the participant warns on stderr that anyone on the network may join.
  std::string profile = "loopback";
  std::uint32_t domain_id = kDefaultDomainId;
  /// The participant name others see (teleop-spy shows it): say the role, e.g. "teleop-slave".
  std::string name = "teleop";
  /// For the `lan` profile on a given host: when set, the IPv4 address that replaces the UDPv4
  /// whitelist of the profile's transports (2.9.1 takes addresses, not interface names).
  std::string interface_address;
  /// When not empty, IPv4 addresses that replace the profile's initial peers.
  std::vector<std::string> initial_peers;
  /// For the `discovery-client` profile: "IP" or "IP:PORT" (default port 11811) of the Fast DDS
  /// discovery server, replacing the profile's server address, optionally preceded by the
  /// server's GUID prefix and "@" (a secured server's prefix is derived from its certificate:
  /// it prints it at startup). A profile without a server is then a SetupError.
  std::string discovery_server;
  /// For a profile with DDS Security: the folder of this participant's credentials (the
  /// profile names its files relative to it; `deploy/security/teleop-pki.sh` makes one per
  /// identity). Empty: DefaultSecurityDir(name).
  std::filesystem::path security_dir;
  /// When not empty, every writer and reader of this participant is in this DDS partition
  /// (e.g. "vehicle_1": the permissions scope a role to its vehicles' partitions). Empty: the
  /// default partition, unless the environment variable TELEOP_DDS_PARTITION names one.
  std::string partition = DefaultPartition();
  /// SCHED_FIFO priority (1..99) of the participant's own threads, those that receive samples
  /// and run its timers, so that CPU load on the host does not delay a command into a false
  /// link-loss stop; 0 leaves them at the creating thread's scheduling. Where the process may
  /// not have it (no CAP_SYS_NICE or RLIMIT_RTPRIO), the participant says so once on stderr
  /// and runs without it, as the control loops do.
  int thread_priority = 0;
  /// Optional listener for discovery callbacks (the spy). Not owned; must outlive this.
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;
};

/// Owns one DomainParticipant. Move-only; deleting it deletes the participant and every
/// entity that Writers and Readers made in it (destroy those first).
class Participant {
 public:
  /// Loads `options.profiles_file` (checking the result), then creates the participant from
  /// `options.profile`. Throws SetupError naming the file and profile when either fails;
  /// never falls back to Fast DDS's built-in defaults.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(Participant&&) noexcept;
  Participant& operator=(Participant&&) noexcept;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] const ParticipantOptions& Options() const noexcept;
  /// The Fast DDS participant, for the apps' wiring and the spy only.
  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant& Native() noexcept;

  class Impl;
  [[nodiscard]] Impl& GetImpl() noexcept { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Loads a profiles file into Fast DDS (once per path and process). Throws SetupError if the
/// file is missing or does not parse. Participant calls it; exposed for tools and tests.
void LoadProfilesFile(const std::filesystem::path& profiles_file);

/// Whether `participant` was created with DDS Security (authentication, access control and
/// cryptography plugins).
[[nodiscard]] bool IsSecured(Participant& participant);


}  // namespace teleop::dds
