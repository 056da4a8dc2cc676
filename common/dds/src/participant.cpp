#include "teleop/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <fstream>
#include <set>
#include <utility>

#include "participant_impl.hpp"

namespace teleop::dds {

namespace fdds = eprosima::fastdds::dds;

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
                     " does not exist (set TELEOP_DDS_DIR or pass --dds-profiles)"};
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

Participant::Impl::Impl(const ParticipantOptions& options) : options_{options} {
  LoadProfilesFile(options_.profiles_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options_.profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw SetupError{"DDS profiles file " + options_.profiles_file.string() +
                     " has no participant profile \"" + options_.profile + "\""};
  }
  qos.name(options_.name);
  // The mask leaves out data_on_readers: a participant listener that takes it swallows
  // every reader's data (the readers' own listeners would never run).
  fdds::StatusMask mask = fdds::StatusMask::none();
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options_.domain_id),
                                             qos, options_.listener, mask);
  if (participant_ == nullptr) {
    throw SetupError{"cannot create a DDS participant from " + Where(options_.profile) +
                     " on domain " + std::to_string(options_.domain_id)};
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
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
    throw SetupError{"cannot create the DDS topic " + topic_name};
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

}  // namespace teleop::dds
