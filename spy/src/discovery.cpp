#include "teleop/spy/discovery.hpp"

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastrtps/utils/IPLocator.h>

#include <sstream>

namespace teleop::spy {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

template <class T>
std::string Str(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

double Seconds(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return -1.0;
  return static_cast<double>(d.to_ns()) * 1e-9;
}

std::string LocatorText(const rtps::Locator_t& locator) {
  const std::string port = std::to_string(locator.port);
  switch (locator.kind) {
    case LOCATOR_KIND_UDPv4:
      return "UDPv4:" + rtps::IPLocator::toIPv4string(locator) + ":" + port;
    case LOCATOR_KIND_UDPv6:
      return "UDPv6:" + rtps::IPLocator::toIPv6string(locator) + ":" + port;
    case LOCATOR_KIND_SHM:
      return "SHM:" + port;
    default:
      return Str(locator);
  }
}

template <class ProxyQos>
EndpointQos QosOf(const ProxyQos& qos) {
  EndpointQos out;
  out.reliability_rank = qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS ? 1 : 0;
  out.reliability = out.reliability_rank == 1 ? "RELIABLE" : "BEST_EFFORT";
  out.durability_rank = static_cast<int>(qos.m_durability.kind);
  static constexpr const char* kDurability[] = {"VOLATILE", "TRANSIENT_LOCAL", "TRANSIENT",
                                                "PERSISTENT"};
  out.durability = kDurability[std::min(out.durability_rank, 3)];
  out.deadline_s = Seconds(qos.m_deadline.period);
  out.liveliness_rank = static_cast<int>(qos.m_liveliness.kind);
  static constexpr const char* kLiveliness[] = {"AUTOMATIC", "MANUAL_BY_PARTICIPANT",
                                                "MANUAL_BY_TOPIC"};
  out.liveliness = kLiveliness[std::min(out.liveliness_rank, 2)];
  out.liveliness_lease_s = Seconds(qos.m_liveliness.lease_duration);
  return out;
}

nlohmann::json QosJson(const EndpointQos& q) {
  return {{"reliability", q.reliability},
          {"durability", q.durability},
          {"deadline_s", q.deadline_s},
          {"liveliness", q.liveliness},
          {"liveliness_lease_s", q.liveliness_lease_s}};
}

// Infinite (-1) is the largest duration.
bool Longer(double a_s, double b_s) {
  if (a_s < 0.0) return b_s >= 0.0;
  if (b_s < 0.0) return false;
  return a_s > b_s;
}

std::string SecondsText(double s) {
  if (s < 0.0) return "inf";
  std::ostringstream out;
  out << s << "s";
  return out.str();
}

}  // namespace

std::vector<std::string> Mismatches(const Endpoint& writer, const Endpoint& reader) {
  std::vector<std::string> reasons;
  if (writer.type != reader.type) {
    reasons.push_back("type: writer " + writer.type + ", reader " + reader.type);
  }
  if (writer.qos.reliability_rank < reader.qos.reliability_rank) {
    reasons.push_back("RELIABILITY: reader wants RELIABLE, writer offers BEST_EFFORT");
  }
  if (writer.qos.durability_rank < reader.qos.durability_rank) {
    reasons.push_back("DURABILITY: reader wants " + reader.qos.durability + ", writer offers " +
                      writer.qos.durability);
  }
  if (Longer(writer.qos.deadline_s, reader.qos.deadline_s)) {
    reasons.push_back("DEADLINE: writer offers " + SecondsText(writer.qos.deadline_s) +
                      ", reader wants " + SecondsText(reader.qos.deadline_s));
  }
  if (writer.qos.liveliness_rank < reader.qos.liveliness_rank ||
      Longer(writer.qos.liveliness_lease_s, reader.qos.liveliness_lease_s)) {
    reasons.push_back("LIVELINESS: writer offers " + writer.qos.liveliness + " " +
                      SecondsText(writer.qos.liveliness_lease_s) + ", reader wants " +
                      reader.qos.liveliness + " " +
                      SecondsText(reader.qos.liveliness_lease_s));
  }
  return reasons;
}

class DiscoveryTable::ListenerImpl final : public fdds::DomainParticipantListener {
 public:
  explicit ListenerImpl(DiscoveryTable& table) : table_{table} {}

  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    const auto& data = info.info;
    const std::string prefix = Str(data.m_guid.guidPrefix);
    const std::lock_guard lock{table_.mutex_};
    if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT ||
        info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) {
      ParticipantRecord record;
      record.guid_prefix = prefix;
      record.name = data.m_participantName.to_string();
      record.secured = !data.identity_token_.class_id().empty();
      for (const auto& property : data.identity_token_.properties()) {
        if (property.name() == "dds.cert.sn") record.certificate_subject = property.value();
      }
      for (const auto* list : {&data.metatraffic_locators, &data.default_locators}) {
        for (const auto& l : list->unicast) record.locators.push_back(LocatorText(l));
        for (const auto& l : list->multicast) record.locators.push_back(LocatorText(l));
      }
      table_.participants_[prefix] = std::move(record);
    } else {
      table_.participants_.erase(prefix);
      std::erase_if(table_.endpoints_, [&](const auto& entry) {
        return entry.second.participant_guid_prefix == prefix;
      });
    }
  }

  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   rtps::ParticipantAuthenticationInfo&& info) override {
    const std::lock_guard lock{table_.mutex_};
    table_.authenticated_[Str(info.guid.guidPrefix)] =
        info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
  }

  void on_publisher_discovery(fdds::DomainParticipant*,
                              rtps::WriterDiscoveryInfo&& info) override {
    Update(info.info, true, info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }

  void on_subscriber_discovery(fdds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    Update(info.info, false, info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER);
  }

 private:
  template <class Proxy>
  void Update(const Proxy& data, bool is_writer, bool removed) {
    const std::string guid = Str(data.guid());
    const std::lock_guard lock{table_.mutex_};
    if (removed) {
      table_.endpoints_.erase(guid);
      return;
    }
    Endpoint endpoint;
    endpoint.guid = guid;
    endpoint.participant_guid_prefix = Str(data.guid().guidPrefix);
    endpoint.is_writer = is_writer;
    endpoint.topic = data.topicName().to_string();
    endpoint.type = data.typeName().to_string();
    endpoint.keyed = data.topicKind() == rtps::WITH_KEY;
    endpoint.qos = QosOf(data.m_qos);
    table_.endpoints_[guid] = std::move(endpoint);
  }

  DiscoveryTable& table_;
};

DiscoveryTable::DiscoveryTable() : listener_{std::make_unique<ListenerImpl>(*this)} {}
DiscoveryTable::~DiscoveryTable() = default;

fdds::DomainParticipantListener* DiscoveryTable::Listener() { return listener_.get(); }

std::vector<ParticipantRecord> DiscoveryTable::Participants() const {
  const std::lock_guard lock{mutex_};
  std::vector<ParticipantRecord> out;
  for (const auto& [k, v] : participants_) out.push_back(v);
  return out;
}

std::vector<Endpoint> DiscoveryTable::Endpoints() const {
  const std::lock_guard lock{mutex_};
  std::vector<Endpoint> out;
  for (const auto& [k, v] : endpoints_) out.push_back(v);
  return out;
}

nlohmann::json DiscoveryTable::ParticipantsJson() const {
  const auto participants = Participants();
  const auto endpoints = Endpoints();
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : participants) {
    nlohmann::json writers = nlohmann::json::array();
    nlohmann::json readers = nlohmann::json::array();
    for (const auto& e : endpoints) {
      if (e.participant_guid_prefix != p.guid_prefix) continue;
      (e.is_writer ? writers : readers).push_back(e.topic);
    }
    out.push_back({{"name", p.name},
                   {"guid_prefix", p.guid_prefix},
                   {"secured", p.secured},
                   {"certificate_subject", p.certificate_subject},
                   {"locators", p.locators},
                   {"writers", writers},
                   {"readers", readers}});
  }
  return out;
}

std::vector<std::string> DiscoveryTable::Unauthenticated() const {
  const std::lock_guard lock{mutex_};
  std::vector<std::string> out;
  for (const auto& [prefix, ok] : authenticated_) {
    if (!ok) out.push_back(prefix);
  }
  return out;
}

nlohmann::json DiscoveryTable::TopicsJson() const {
  const auto participants = Participants();
  const auto endpoints = Endpoints();
  std::map<std::string, std::string> names;
  for (const auto& p : participants) names[p.guid_prefix] = p.name;
  std::map<std::string, std::vector<const Endpoint*>> by_topic;
  for (const auto& e : endpoints) by_topic[e.topic].push_back(&e);

  nlohmann::json out = nlohmann::json::array();
  for (const auto& [topic, list] : by_topic) {
    nlohmann::json writers = nlohmann::json::array();
    nlohmann::json readers = nlohmann::json::array();
    nlohmann::json mismatches = nlohmann::json::array();
    std::string type;
    bool keyed = false;
    for (const Endpoint* e : list) {
      type = e->type;
      keyed = keyed || e->keyed;
      const auto name_it = names.find(e->participant_guid_prefix);
      nlohmann::json entry = {
          {"participant", name_it == names.end() ? std::string{"?"} : name_it->second},
          {"guid", e->guid},
          {"type", e->type},
          {"keyed", e->keyed},
          {"qos", QosJson(e->qos)}};
      (e->is_writer ? writers : readers).push_back(entry);
    }
    for (const Endpoint* w : list) {
      if (!w->is_writer) continue;
      for (const Endpoint* r : list) {
        if (r->is_writer) continue;
        for (const auto& reason : Mismatches(*w, *r)) {
          mismatches.push_back({{"writer", w->guid}, {"reader", r->guid}, {"reason", reason}});
        }
      }
    }
    out.push_back({{"topic", topic},
                   {"type", type},
                   {"keyed", keyed},
                   {"writers", writers},
                   {"readers", readers},
                   {"mismatches", mismatches}});
  }
  return out;
}

std::string ParticipantsText(const nlohmann::json& participants) {
  std::ostringstream out;
  for (const auto& p : participants) {
    const std::string name = p["name"].get<std::string>();
    const std::string subject = p.value("certificate_subject", std::string{});
    out << (name.empty() && p.value("secured", false)
                ? "(DDS Security, certificate " + (subject.empty() ? std::string{"?"} : subject) + ")"
                : name)
        << "  (" << p["guid_prefix"].get<std::string>() << ")\n  locators:";
    for (const auto& l : p["locators"]) out << ' ' << l.get<std::string>();
    out << "\n  writes:";
    for (const auto& t : p["writers"]) out << ' ' << t.get<std::string>();
    out << "\n  reads:";
    for (const auto& t : p["readers"]) out << ' ' << t.get<std::string>();
    out << '\n';
  }
  return out.str();
}

std::string TopicsText(const nlohmann::json& topics) {
  std::ostringstream out;
  for (const auto& t : topics) {
    out << t["topic"].get<std::string>() << "  type " << t["type"].get<std::string>()
        << (t["keyed"].get<bool>() ? "  keyed" : "  not keyed") << '\n';
    for (const char* side : {"writers", "readers"}) {
      for (const auto& e : t[side]) {
        const auto& q = e["qos"];
        out << "  " << (side[0] == 'w' ? "writer " : "reader ")
            << e["participant"].get<std::string>() << "  " << q["reliability"].get<std::string>()
            << ' ' << q["durability"].get<std::string>() << " deadline "
            << SecondsText(q["deadline_s"].get<double>()) << " liveliness "
            << q["liveliness"].get<std::string>() << ' '
            << SecondsText(q["liveliness_lease_s"].get<double>()) << '\n';
      }
    }
    // A vehicle obeys one commander: a second writer of its commands is an attacker, a second
    // simulator or a stale process, and the slave ignores it (its Health counts it).
    if (t["topic"] == "teleop/driver_controls" && t["writers"].size() > 1) {
      out << "  WARNING " << t["writers"].size()
          << " writers of driver controls: each vehicle obeys one of them and ignores the rest\n";
    }
    for (const auto& m : t["mismatches"]) {
      out << "  QoS MISMATCH " << m["reason"].get<std::string>() << "  (writer "
          << m["writer"].get<std::string>() << ", reader " << m["reader"].get<std::string>()
          << ")\n";
    }
  }
  return out.str();
}

}  // namespace teleop::spy
