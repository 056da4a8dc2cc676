#include "teleop/dds/serialized.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <type_traits>
#include <utility>

#include "participant_impl.hpp"
#include "register_types.hpp"
#include "teleop/dds/clock.hpp"
#include "teleop/dds/wire.hpp"

namespace teleop::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::types::ReturnCode_t;
using Bytes = std::vector<std::uint8_t>;

namespace {

namespace w = teleop::msg;

// The key members by IDL name, as text.
std::map<std::string, std::string> KeyOf(const w::DriverControls& s) { return {{"vehicle_id", std::to_string(s.vehicle_id())}}; }
std::map<std::string, std::string> KeyOf(const w::EmergencyStop& s) {
  return {{"vehicle_id", std::to_string(s.vehicle_id())}, {"station", s.station().to_string()}};
}
std::map<std::string, std::string> KeyOf(const w::VehicleState& s) { return {{"vehicle_id", std::to_string(s.vehicle_id())}}; }
std::map<std::string, std::string> KeyOf(const w::Ranges& s) { return {{"vehicle_id", std::to_string(s.vehicle_id())}}; }
std::map<std::string, std::string> KeyOf(const w::PlatformState& s) { return {{"platform_id", std::to_string(s.platform_id())}}; }
std::map<std::string, std::string> KeyOf(const w::Health& s) {
  return {{"system_id", std::to_string(s.system_id())},
          {"role", std::to_string(static_cast<std::uint32_t>(s.role()))}};
}

// Decodes serialized bytes with the generated type support. False on short or broken data.
template <class WireT>
bool Decode(typename WireT::PubSub& type, std::span<const std::uint8_t> cdr,
            typename WireT::Type& out) {
  if (cdr.size() < 4) return false;
  SerializedPayload_t payload{static_cast<std::uint32_t>(cdr.size())};
  std::memcpy(payload.data, cdr.data(), cdr.size());
  payload.length = static_cast<std::uint32_t>(cdr.size());
  return type.deserialize(&payload, &out);
}

template <class WireT>
bool Describe(typename WireT::PubSub& type, std::span<const std::uint8_t> cdr,
              SerializedSample& out) {
  typename WireT::Type value;
  if (!Decode<WireT>(type, cdr, value)) return false;
  out.source_stamp_ns = value.source_stamp_ns();
  out.sequence_number = value.sequence_number();
  out.key = KeyOf(value);
  return true;
}

// A type support that keeps samples as their serialized bytes (a Bytes object) and has the
// generated type's name, size bound and key, so that it matches the generated type's writers
// and readers. The key is found by decoding with the generated type support.
template <class WireT>
class SerializedType final : public fdds::TopicDataType {
 public:
  SerializedType() {
    setName(typed_.getName());
    m_typeSize = typed_.m_typeSize;
    m_isGetKeyDefined = typed_.m_isGetKeyDefined;
  }

  bool serialize(void* data, SerializedPayload_t* payload) override {
    const Bytes& bytes = *static_cast<const Bytes*>(data);
    if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    // The encapsulation's second byte: 0x00 CDR big-endian, 0x01 little-endian.
    payload->encapsulation = bytes[1] == 0 ? CDR_BE : CDR_LE;
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    Bytes& bytes = *static_cast<Bytes*>(data);
    bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto size = static_cast<std::uint32_t>(static_cast<const Bytes*>(data)->size());
    return [size] { return size; };
  }
  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5) override {
    if (!m_isGetKeyDefined) return false;
    const std::lock_guard lock{mutex_};  // the generated getKey shares one key buffer
    typename WireT::Type value;
    if (!Decode<WireT>(typed_, *static_cast<const Bytes*>(data), value)) return false;
    return typed_.getKey(&value, handle, force_md5);
  }

 private:
  std::mutex mutex_;
  typename WireT::PubSub typed_;
};

fdds::TypeSupport MakeSerializedType(TopicId topic) {
  return internal::WithWire(topic, []<class WireT>(std::type_identity<WireT>) {
    return fdds::TypeSupport{new SerializedType<WireT>()};
  });
}

}  // namespace

bool DescribeSerialized(TopicId topic, std::span<const std::uint8_t> cdr,
                        SerializedSample& out) {
  return internal::WithWire(topic, [&]<class WireT>(std::type_identity<WireT>) {
    typename WireT::PubSub type;
    return Describe<WireT>(type, cdr, out);
  });
}

class SerializedReader::Impl final : public fdds::DataReaderListener {
 public:
  Impl(Participant& participant, TopicId topic, const std::string& profile, Callback on_sample)
      : participant_{participant.GetImpl()}, topic_{topic}, on_sample_{std::move(on_sample)} {
    internal::RegisterWireTypes();
    const std::string topic_name{Info(topic).topic_name};
    fdds::Topic& dds_topic = participant_.GetTopic(topic_name, MakeSerializedType(topic));
    fdds::Subscriber& subscriber = participant_.GetSubscriber();
    fdds::DataReaderQos qos;
    if (subscriber.get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw SetupError{"no data_reader profile \"" + profile + "\" in " +
                       participant_.Options().profiles_file.string()};
    }
    reader_ = subscriber.create_datareader(&dds_topic, qos, this, fdds::StatusMask::all());
    if (reader_ == nullptr) {
      throw SetupError{"cannot create the DDS reader of " + topic_name + " from " +
                       participant_.Where(profile) +
                       participant_.RefusalHint("subscribe to", topic_name)};
    }
  }
  ~Impl() override {
    reader_->set_listener(nullptr);
    participant_.GetSubscriber().delete_datareader(reader_);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void on_data_available(fdds::DataReader* reader) override {
    const std::lock_guard lock{mutex_};
    fdds::SampleInfo info;
    while (reader->take_next_sample(&bytes_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // a dispose or unregister notification
      SerializedSample sample;
      sample.reception_stamp_ns = RealtimeNowNs();
      sample.cdr = bytes_;
      // A sample that does not decode is still what was sent: it is kept, with no key.
      (void)DescribeSerialized(topic_, sample.cdr, sample);
      on_sample_(std::move(sample));
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched_.store(status.current_count);
  }
  int Matched() const noexcept { return matched_.load(); }

 private:
  Participant::Impl& participant_;
  TopicId topic_;
  Callback on_sample_;
  fdds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  Bytes bytes_;
  std::atomic<int> matched_{0};
};

SerializedReader::SerializedReader(Participant& participant, TopicId topic,
                                   const std::string& profile, Callback on_sample)
    : impl_{std::make_unique<Impl>(participant, topic, profile, std::move(on_sample))} {}
SerializedReader::~SerializedReader() = default;
SerializedReader::SerializedReader(SerializedReader&&) noexcept = default;
SerializedReader& SerializedReader::operator=(SerializedReader&&) noexcept = default;
int SerializedReader::MatchedWriters() const noexcept { return impl_->Matched(); }

class SerializedWriter::Impl final : public fdds::DataWriterListener {
 public:
  Impl(Participant& participant, TopicId topic, const std::string& profile_name)
      : participant_{participant.GetImpl()}, topic_{topic} {
    internal::RegisterWireTypes();
    const TopicInfo& info = Info(topic);
    const std::string topic_name{info.topic_name};
    const std::string profile = profile_name.empty() ? std::string{info.writer_profile} : profile_name;
    fdds::Topic& dds_topic = participant_.GetTopic(topic_name, MakeSerializedType(topic));
    fdds::Publisher& publisher = participant_.GetPublisher();
    fdds::DataWriterQos qos;
    if (publisher.get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw SetupError{"no data_writer profile \"" + profile + "\" in " +
                       participant_.Options().profiles_file.string()};
    }
    writer_ = publisher.create_datawriter(&dds_topic, qos, this, fdds::StatusMask::all());
    if (writer_ == nullptr) {
      throw SetupError{"cannot create the DDS writer of " + topic_name + " from " +
                       participant_.Where(profile) +
                       participant_.RefusalHint("publish", topic_name)};
    }
  }
  ~Impl() override {
    writer_->set_listener(nullptr);
    participant_.GetPublisher().delete_datawriter(writer_);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  bool Write(std::span<const std::uint8_t> cdr) noexcept {
    try {
      const std::lock_guard lock{mutex_};
      // Bytes that are not a sample of this type never go out: a reader of the contract
      // would drop them, another vendor's might not.
      if (!DescribeSerialized(topic_, cdr, described_)) return false;
      bytes_.assign(cdr.begin(), cdr.end());
      return writer_->write(&bytes_);
    } catch (const std::exception&) {
      return false;  // out of memory
    }
  }
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    matched_.store(status.current_count);
  }
  int Matched() const noexcept { return matched_.load(); }

 private:
  Participant::Impl& participant_;
  TopicId topic_;
  fdds::DataWriter* writer_ = nullptr;
  std::mutex mutex_;
  Bytes bytes_;
  SerializedSample described_;
  std::atomic<int> matched_{0};
};

SerializedWriter::SerializedWriter(Participant& participant, TopicId topic,
                                   const std::string& profile)
    : impl_{std::make_unique<Impl>(participant, topic, profile)} {}
SerializedWriter::~SerializedWriter() = default;
SerializedWriter::SerializedWriter(SerializedWriter&&) noexcept = default;
SerializedWriter& SerializedWriter::operator=(SerializedWriter&&) noexcept = default;
bool SerializedWriter::Write(std::span<const std::uint8_t> cdr) noexcept { return impl_->Write(cdr); }
int SerializedWriter::MatchedReaders() const noexcept { return impl_->Matched(); }

}  // namespace teleop::dds
