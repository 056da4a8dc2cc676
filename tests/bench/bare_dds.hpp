#pragma once
// Bare Fast DDS entities for the benchmarks that compare the project's paths with plain Fast
// DDS: a topic of a generated wire type, and a DataWriter / DataReader whose QoS comes from a
// profile of the project's XML file (the same profiles the teleop::dds wrappers use). Setup
// only; each throws std::runtime_error when Fast DDS refuses.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <stdexcept>
#include <string>
#include <string_view>

namespace teleop::bench {

/// The topic `name` of the wire type `PubSub` (a fastddsgen PubSubType), created once per
/// participant. The type is registered without type information, as the wrappers register it
/// (if they did already, registering again is a no-op).
template <class PubSub>
eprosima::fastdds::dds::Topic* BareTopic(eprosima::fastdds::dds::DomainParticipant& participant,
                                         const std::string& name) {
  namespace fdds = eprosima::fastdds::dds;
  fdds::TypeSupport type{new PubSub()};
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  type.register_type(&participant);
  if (auto* existing = dynamic_cast<fdds::Topic*>(participant.lookup_topicdescription(name))) {
    return existing;
  }
  auto* topic = participant.create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error{"bare topic " + name};
  return topic;
}

/// A DataWriter on `topic` with the QoS of the data_writer profile `profile`.
inline eprosima::fastdds::dds::DataWriter* MakeBareWriter(eprosima::fastdds::dds::Publisher& publisher,
                                                          eprosima::fastdds::dds::Topic* topic,
                                                          std::string_view profile) {
  eprosima::fastdds::dds::DataWriterQos qos;
  if (publisher.get_datawriter_qos_from_profile(std::string{profile}, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error{"no profile " + std::string{profile}};
  }
  auto* writer = publisher.create_datawriter(topic, qos);
  if (writer == nullptr) throw std::runtime_error{"bare writer"};
  return writer;
}

/// A DataReader on `topic` with the QoS of the data_reader profile `profile`, calling
/// `listener` (not owned; it must outlive the reader).
inline eprosima::fastdds::dds::DataReader* MakeBareReader(
    eprosima::fastdds::dds::Subscriber& subscriber, eprosima::fastdds::dds::Topic* topic,
    std::string_view profile, eprosima::fastdds::dds::DataReaderListener* listener) {
  eprosima::fastdds::dds::DataReaderQos qos;
  if (subscriber.get_datareader_qos_from_profile(std::string{profile}, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error{"no profile " + std::string{profile}};
  }
  auto* reader = subscriber.create_datareader(topic, qos, listener);
  if (reader == nullptr) throw std::runtime_error{"bare reader"};
  return reader;
}

}  // namespace teleop::bench
