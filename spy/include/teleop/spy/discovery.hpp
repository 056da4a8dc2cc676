#pragma once
// What the spy learns from discovery: participants, and the writers and readers of every
// topic with their QoS. Fed by a Fast DDS DomainParticipantListener.

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace eprosima::fastdds::dds {
class DomainParticipantListener;
}

namespace teleop::spy {

struct EndpointQos {
  std::string reliability;   ///< "BEST_EFFORT" or "RELIABLE"
  std::string durability;    ///< "VOLATILE", "TRANSIENT_LOCAL", ...
  double deadline_s = -1.0;  ///< -1: infinite
  std::string liveliness;    ///< "AUTOMATIC", "MANUAL_BY_PARTICIPANT", "MANUAL_BY_TOPIC"
  double liveliness_lease_s = -1.0;  ///< -1: infinite
  int reliability_rank = 0;  ///< for the match check: 0 best effort, 1 reliable
  int durability_rank = 0;   ///< 0 volatile .. 3 persistent
  int liveliness_rank = 0;   ///< 0 automatic .. 2 manual by topic
};

struct Endpoint {
  std::string guid;
  std::string participant_guid_prefix;
  bool is_writer = false;
  std::string topic;
  std::string type;
  bool keyed = false;
  EndpointQos qos;
};

struct ParticipantRecord {
  std::string guid_prefix;
  std::string name;
  std::vector<std::string> locators;  ///< "UDPv4:127.0.0.1:7411", "SHM:..."
  /// It announces a DDS Security identity: a spy without credentials of its CA sees only
  /// this announcement (no name, no topic, no sample).
  bool secured = false;
  /// A secured participant's certificate subject, from its announcement (e.g.
  /// "/O=site/CN=slave"): who it is, where teleop's secured participants announce no name.
  std::string certificate_subject;
  bool alive = true;
};

/// A reason why a writer and a reader of one topic do not match; empty when they do.
std::vector<std::string> Mismatches(const Endpoint& writer, const Endpoint& reader);

class DiscoveryTable {
 public:
  DiscoveryTable();
  ~DiscoveryTable();
  DiscoveryTable(const DiscoveryTable&) = delete;
  DiscoveryTable& operator=(const DiscoveryTable&) = delete;

  /// The listener to pass to the participant. Owned by this table.
  eprosima::fastdds::dds::DomainParticipantListener* Listener();

  std::vector<ParticipantRecord> Participants() const;
  std::vector<Endpoint> Endpoints() const;
  /// Participants whose DDS Security authentication with this spy failed (another CA, a
  /// revoked or expired certificate, permissions for another domain): GUID prefixes.
  std::vector<std::string> Unauthenticated() const;

  /// For output: all participants with their endpoints / all topics with writers, readers
  /// and QoS mismatches.
  nlohmann::json ParticipantsJson() const;
  nlohmann::json TopicsJson() const;

  class ListenerImpl;

 private:
  friend class ListenerImpl;
  mutable std::mutex mutex_;
  std::map<std::string, ParticipantRecord> participants_;
  std::map<std::string, Endpoint> endpoints_;
  std::map<std::string, bool> authenticated_;  // by GUID prefix: the last outcome
  std::unique_ptr<ListenerImpl> listener_;
};

/// Human-readable renderings of the JSON above.
std::string ParticipantsText(const nlohmann::json& participants);
std::string TopicsText(const nlohmann::json& topics);

}  // namespace teleop::spy
