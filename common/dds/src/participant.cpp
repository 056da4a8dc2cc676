#include "teleop/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/config.h>
#include <fastrtps/utils/IPLocator.h>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <iostream>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <utility>

#include "participant_impl.hpp"
#include "security.hpp"
#include "teleop/core/realtime_priority.hpp"

namespace teleop::dds {

namespace fdds = eprosima::fastdds::dds;

// Fast DDS's well-known discovery server port (`fastdds discovery -p`'s default).
constexpr std::uint32_t kDiscoveryServerPort = 11811;

void LoadProfilesFile(const std::filesystem::path& profiles_file) {
  // Fast DDS keeps loaded profiles in one process-wide table; remember which files went in.
  static std::mutex mutex;
  static std::set<std::filesystem::path> loaded;
  const std::lock_guard lock{mutex};
  std::error_code error;
  const auto canonical = std::filesystem::weakly_canonical(profiles_file, error);
  if (loaded.contains(canonical)) {
    return;
  }
  if (!std::filesystem::is_regular_file(profiles_file, error)) {
    throw SetupError{"DDS profiles file " + profiles_file.string() +
                     " does not exist (set TELEOP_DDS_DIR or pass --profiles-file)"};
  }
  if (std::ifstream probe{profiles_file}; !probe.good()) {
    throw SetupError{"DDS profiles file " + profiles_file.string() + " cannot be read"};
  }
  const auto rc = fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(
      profiles_file.string());
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw SetupError{"DDS profiles file " + profiles_file.string() +
                     " is not a valid Fast DDS profiles file (Fast DDS printed the reason "
                     "above; unknown or misspelt tags are rejected)"};
  }
  loaded.insert(canonical);
}

namespace {

bool IsIPv4(const std::string& address) {
  return eprosima::fastrtps::rtps::IPLocator::isIPv4(address) &&
         std::count(address.begin(), address.end(), '.') == 3;
}

// Whether `address` belongs to an interface of this host that is up and running.
bool IsLocalRunningAddress(const std::string& address) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return false;
  bool found = false;
  for (const ifaddrs* it = list; it != nullptr && !found; it = it->ifa_next) {
    if (it->ifa_addr == nullptr || it->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    sockaddr_in in{};
    std::memcpy(&in, it->ifa_addr, sizeof in);
    inet_ntop(AF_INET, &in.sin_addr, text, sizeof text);
    const unsigned required = IFF_UP | IFF_RUNNING;
    found = address == text && (it->ifa_flags & required) == required;
  }
  freeifaddrs(list);
  return found;
}

// Fast DDS creates a participant whose whitelist matches no interface (only logging "All
// whitelist interfaces were filtered out"): it then silently has no UDP at all. Here that is a
// startup error. The loopback address is exempt (its profile also has shared memory).
void CheckWhitelists(const ParticipantOptions& options, const fdds::DomainParticipantQos& qos) {
  for (const auto& transport : qos.transport().user_transports) {
    auto udp =
        std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(transport);
    if (!udp) continue;
    for (const std::string& address : udp->interfaceWhiteList) {
      if (address != "127.0.0.1" && !IsLocalRunningAddress(address)) {
        throw SetupError{"DDS profile \"" + options.profile + "\" of " +
                         options.profiles_file.string() + " wants UDPv4 on " + address +
                         ", which is not the address of an interface of this host that is up "
                         "(pass the right one with --interface)"};
      }
    }
  }
}

// The command-line or configuration overrides of a deployment profile's addresses.
void ApplyOverrides(const ParticipantOptions& options, fdds::DomainParticipantQos& qos) {
  if (!options.interface_address.empty()) {
    if (!IsIPv4(options.interface_address)) {
      throw SetupError{"interface address \"" + options.interface_address +
                       "\" is not an IPv4 address (Fast DDS 2.9 whitelists take addresses)"};
    }
    for (auto& transport : qos.transport().user_transports) {
      if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
              transport)) {
        // A copy: the descriptor object is shared with Fast DDS's profile table.
        auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
        copy->interfaceWhiteList = {options.interface_address};
        transport = copy;
      }
    }
  }
  if (!options.initial_peers.empty()) {
    auto& peers = qos.wire_protocol().builtin.initialPeersList;
    peers.clear();
    for (const auto& address : options.initial_peers) {
      if (!IsIPv4(address)) {
        throw SetupError{"initial peer \"" + address + "\" is not an IPv4 address"};
      }
      eprosima::fastrtps::rtps::Locator_t locator;
      locator.kind = LOCATOR_KIND_UDPv4;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
      peers.push_back(locator);
    }
  }
  if (!options.discovery_server.empty()) {
    // "PREFIX@" names the server's GUID prefix too: with DDS Security the server's prefix is
    // derived from its certificate (the authentication plugin adjusts it), so it is not the
    // one its profile gives; the server prints it at startup.
    std::string text = options.discovery_server;
    std::optional<eprosima::fastrtps::rtps::GuidPrefix_t> prefix;
    if (const std::size_t at = text.find('@'); at != std::string::npos) {
      eprosima::fastrtps::rtps::RemoteServerAttributes parsed;
      if (!parsed.ReadguidPrefix(text.substr(0, at).c_str()) ||
          std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '.') != 11) {
        throw SetupError{"discovery server \"" + options.discovery_server +
                         "\": the GUID prefix before @ must be 12 hex bytes, e.g. "
                         "44.53.00.5f.45.50.52.4f.53.49.4d.41"};
      }
      prefix = parsed.guidPrefix;
      text = text.substr(at + 1);
    }
    const std::size_t colon = text.find(':');
    const std::string address = text.substr(0, colon);
    std::uint32_t port = kDiscoveryServerPort;
    if (colon != std::string::npos) {
      const std::string digits = text.substr(colon + 1);
      const auto [end, error] =
          std::from_chars(digits.data(), digits.data() + digits.size(), port);
      if (error != std::errc{} || end != digits.data() + digits.size() || port == 0 ||
          port > 65535) {
        throw SetupError{"discovery server \"" + text + "\": the port must be in 1..65535"};
      }
    }
    if (!IsIPv4(address)) {
      throw SetupError{"discovery server \"" + text + "\" is not IPv4[:PORT]"};
    }
    auto& servers = qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
    if (servers.empty()) {
      throw SetupError{"profile \"" + options.profile +
                       "\" has no discovery server to replace (use discovery-client)"};
    }
    eprosima::fastrtps::rtps::Locator_t locator;
    locator.kind = LOCATOR_KIND_UDPv4;
    locator.port = port;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
    for (auto& server : servers) {
      server.metatrafficUnicastLocatorList.clear();
      server.metatrafficUnicastLocatorList.push_back(locator);
      if (prefix) server.guidPrefix = *prefix;
    }
  }
}

// Fast DDS has a secure discovery server from 2.10 on. Before that a secured server
// authenticates its clients, but the clients never match each other's endpoints: the vehicle
// would wait for its master forever with nothing said. So that combination is a setup error
// that names the way out.
void RefuseAnUnsupportedSecuredDiscoveryServer(const ParticipantOptions& options,
                                                const fdds::DomainParticipantQos& qos,
                                                bool secured) {
  constexpr bool kHasSecureDiscoveryServer =
      FASTRTPS_VERSION_MAJOR > 2 || (FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR >= 10);
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  const DiscoveryProtocol_t protocol = qos.wire_protocol().builtin.discovery_config.discoveryProtocol;
  const bool through_a_server = protocol != DiscoveryProtocol_t::SIMPLE &&
                                protocol != DiscoveryProtocol_t::NONE;
  if (kHasSecureDiscoveryServer || !secured || !through_a_server) return;
  throw SetupError{"DDS profile \"" + options.profile + "\" asks for a discovery server with DDS "
                   "Security, which this build's Fast DDS " FASTRTPS_VERSION_STR " does not "
                   "have (it came with Fast DDS 2.10: the clients of a secured server never "
                   "match each other). Use profile \"lan\" with --peer HOST for each other "
                   "host (secured, unicast discovery, no multicast needed), or \"" +
                   options.profile + "-insecure\" on a network that only the site reaches"};
}

// Fast DDS 2.9 has no thread settings of its own (they came with 2.13): its threads start in
// create_participant and inherit the creating thread's scheduling (PTHREAD_INHERIT_SCHED, the
// default of std::thread). So the creating thread takes the priority for that call.
// A priority out of range is a bad setup here; one the host refuses is only a warning.
int CheckedThreadPriority(int priority) {
  if (priority > 99) throw SetupError{"DDS thread priority " + std::to_string(priority) +
                                      " is not a SCHED_FIFO priority (1..99)"};
  return priority;
}

void WarnIfRefused(const ScopedFifoPriority& priority, int asked) {
  if (priority.refusal().empty()) return;
  std::cerr << "teleop: the DDS participant's threads run without SCHED_FIFO priority " << asked
            << ": " << priority.refusal() << " (grant LimitRTPRIO, or run with CAP_SYS_NICE)\n";
}

}  // namespace

Participant::Impl::Impl(const ParticipantOptions& options) : options_{options} {
  LoadProfilesFile(options_.profiles_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  constexpr std::string_view kInsecure = "-insecure";
  const bool defined = factory->get_participant_qos_from_profile(options_.profile, qos) ==
                       eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  const bool insecure = std::string_view{options_.profile}.ends_with(kInsecure);
  if (!defined && !(insecure && factory->get_participant_qos_from_profile(
                                    options_.profile.substr(0, options_.profile.size() -
                                                                   kInsecure.size()),
                                    qos) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)) {
    throw SetupError{"DDS profiles file " + options_.profiles_file.string() +
                     " has no participant profile \"" + options_.profile + "\""};
  }
  if (insecure) internal::RemoveSecurity(qos);
  ApplyOverrides(options_, qos);
  CheckWhitelists(options_, qos);
  secured_ = internal::IsSecured(qos);
  RefuseAnUnsupportedSecuredDiscoveryServer(options_, qos, secured_);
  if (secured_) {
    security_dir_ = options_.security_dir.empty() ? DefaultSecurityDir(options_.name)
                                                  : options_.security_dir;
    internal::PrepareCredentials(qos, security_dir_, options_.domain_id,
                                 std::chrono::system_clock::now());
    // The participant announcement (SPDP) is plain text even on a secured domain, so a
    // secured participant does not announce its role there; its certificate says who it is.
    qos.name("");
    // Nor, for the same reason, this host's name, the user and the process id, which Fast DDS
    // puts there by default.
    std::erase_if(qos.properties().properties(), [](const auto& property) {
      return property.name().rfind("fastdds.physical_data.", 0) == 0;
    });
  } else {
    qos.name(options_.name);
    if (options_.profile != "loopback") {
      std::cerr << "teleop: WARNING: DDS profile \"" << options_.profile << "\" of "
                << options_.profiles_file.string()
                << " runs WITHOUT DDS Security: anyone who reaches this network can read every "
                   "topic and can drive and stop the vehicle\n";
    }
  }
  // The mask leaves out data_on_readers: a participant listener that takes it swallows
  // every reader's data (the readers' own listeners would never run).
  fdds::StatusMask mask = fdds::StatusMask::none();
  {
    const ScopedFifoPriority priority{CheckedThreadPriority(options_.thread_priority)};
    WarnIfRefused(priority, options_.thread_priority);
    participant_ = factory->create_participant(
        static_cast<fdds::DomainId_t>(options_.domain_id), qos, options_.listener, mask);
  }
  if (participant_ == nullptr) {
    throw SetupError{"cannot create a DDS participant from " + Where(options_.profile) +
                     " on domain " + std::to_string(options_.domain_id) +
                     (secured_ ? " with the DDS Security credentials of " +
                                     security_dir_.string() +
                                     " (they passed teleop's checks; Fast DDS printed its "
                                     "reason above)"
                               : std::string{})};
  }
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!options_.partition.empty()) {
    publisher_qos.partition().push_back(options_.partition.c_str());
    subscriber_qos.partition().push_back(options_.partition.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw SetupError{"cannot create the DDS publisher/subscriber of " + Where(options_.profile)};
  }
}

Participant::Impl::~Impl() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

std::string Participant::Impl::Where(const std::string& profile) const {
  return options_.profiles_file.string() + ", profile \"" + profile + "\"";
}

std::string Participant::Impl::RefusalHint(const char* verb, const std::string& topic) const {
  if (!secured_) return "";
  return " (DDS Security: do the permissions of " + security_dir_.string() + " let this role " +
         verb + " " + topic + " on domain " + std::to_string(options_.domain_id) +
         (options_.partition.empty() ? std::string{" in the default partition"}
                                     : " in partition \"" + options_.partition + "\"") +
         "?)";
}

fdds::Topic& Participant::Impl::GetTopic(const std::string& topic_name, fdds::TypeSupport type) {
  const std::lock_guard lock{mutex_};
  if (auto it = topics_.find(topic_name); it != topics_.end()) {
    return *it->second;
  }
  // Type information would make other vendors' readers ignore ours (Cyclone rejects it).
  type->auto_fill_type_information(false);
  // Announcing the type object makes every receiving Fast DDS 2.9.1 participant rebuild a
  // dynamic type from it during discovery, which crashed (SIGSEGV in
  // TypeObjectFactory::get_key_from_hash, on the keyed types) for the spy and for a
  // publisher when both ran in a namespace with a second interface. Every peer has the
  // types compiled in, so the type object stays local.
  type->auto_fill_type_object(false);
  const std::string type_name = type.get_type_name();
  if (type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw SetupError{"cannot register the DDS type " + type_name};
  }
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw SetupError{"cannot create the DDS topic " + topic_name +
                     RefusalHint("publish or subscribe to", topic_name)};
  }
  topics_.emplace(topic_name, topic);
  return *topic;
}

Participant::Participant(const ParticipantOptions& options)
    : impl_{std::make_unique<Impl>(options)} {}
Participant::~Participant() = default;
Participant::Participant(Participant&&) noexcept = default;
Participant& Participant::operator=(Participant&&) noexcept = default;

const ParticipantOptions& Participant::Options() const noexcept { return impl_->Options(); }
fdds::DomainParticipant& Participant::Native() noexcept { return impl_->Native(); }

bool IsSecured(Participant& participant) { return participant.GetImpl().Secured(); }

}  // namespace teleop::dds

// Fast DDS 2.9.1 deletes its RTPSWriter with a mismatched size (88 bytes allocated, 56 freed,
// inside the library), which AddressSanitizer reports whenever any writer is deleted. Every
// binary that makes a participant links this file: silence that one check for them, so the
// sanitizer builds still find our own errors. Has no effect without AddressSanitizer.
extern "C" const char* __asan_default_options();  // NOLINT: the sanitizer's hook
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
