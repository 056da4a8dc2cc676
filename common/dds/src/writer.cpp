#include "teleop/dds/writer.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <mutex>

#include "participant_impl.hpp"
#include "register_types.hpp"
#include "teleop/dds/clock.hpp"
#include "teleop/dds/wire.hpp"

namespace teleop::dds {

namespace fdds = eprosima::fastdds::dds;

template <class Msg>
class Writer<Msg>::Impl final : public fdds::DataWriterListener {
 public:
  using WireT = internal::Wire<Msg>;

  Impl(Participant& participant, WriterOptions options)
      : participant_{participant.GetImpl()}, options_{std::move(options)} {
    internal::RegisterWireTypes();
    const TopicInfo& info = Info(TopicOf<Msg>::kId);
    const std::string profile =
        options_.profile.empty() ? std::string{info.writer_profile} : options_.profile;
    fdds::Topic& topic = participant_.GetTopic(std::string{info.topic_name},
                                               fdds::TypeSupport{new typename WireT::PubSub()});
    fdds::Publisher& publisher = participant_.GetPublisher();
    fdds::DataWriterQos qos;
    if (publisher.get_datawriter_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw SetupError{"no data_writer profile \"" + profile + "\" in " +
                       participant_.Options().profiles_file.string()};
    }
    writer_ = publisher.create_datawriter(&topic, qos, this, fdds::StatusMask::all());
    if (writer_ == nullptr) {
      throw SetupError{"cannot create the DDS writer of " + std::string{info.topic_name} +
                       " from " + participant_.Where(profile) +
                       participant_.RefusalHint("publish", std::string{info.topic_name})};
    }
  }

  ~Impl() override {
    if (writer_ != nullptr) {
      writer_->set_listener(nullptr);
      participant_.GetPublisher().delete_datawriter(writer_);
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  bool Write(const Msg& message) noexcept {
    const std::lock_guard lock{mutex_};
    WireT::ToWire(message, wire_);
    const bool written = writer_->write(&wire_);
    const std::lock_guard status_lock{status_mutex_};
    ++(written ? status_.written : status_.write_errors);
    return written;
  }

  bool Publish(Msg& message) noexcept {
    {
      const std::lock_guard lock{mutex_};
      message.header.sequence_number = ++sequence_;
    }
    message.header.source_stamp_ns = RealtimeNowNs();
    return Write(message);
  }

  WriterStatus Status() const noexcept {
    const std::lock_guard lock{status_mutex_};
    return status_;
  }

  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& info) override {
    Report({info.current_count_change >= 0 ? EventKind::kMatched : EventKind::kUnmatched,
            info.current_count, 0},
           [&](WriterStatus& s) { s.matched_readers = info.current_count; });
  }
  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus& info) override {
    Report({EventKind::kDeadlineMissed, static_cast<std::int32_t>(info.total_count), 0},
           [&](WriterStatus& s) { s.deadline_missed = static_cast<std::uint64_t>(info.total_count); });
  }
  void on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& info) override {
    Report({EventKind::kLivelinessLost, static_cast<std::int32_t>(info.total_count), 0},
           [&](WriterStatus& s) { s.liveliness_lost = static_cast<std::uint64_t>(info.total_count); });
  }
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& info) override {
    const auto policy = static_cast<std::uint32_t>(info.last_policy_id);
    Report({EventKind::kIncompatibleQos, static_cast<std::int32_t>(info.total_count), policy}, [&](WriterStatus& s) {
      s.incompatible_qos = static_cast<std::uint64_t>(info.total_count);
      s.last_incompatible_policy = policy;
    });
  }

  fdds::DataWriter* writer_ = nullptr;

 private:
  // Fast DDS calls the listener holding its DataWriter's mutex, which write() takes too: the
  // listener must not wait for mutex_, held across write(); it takes only status_mutex_.
  template <class Update>
  void Report(const Event& event, Update update) {
    {
      const std::lock_guard lock{status_mutex_};
      update(status_);
    }
    if (options_.on_event) options_.on_event(event);
  }

  Participant::Impl& participant_;
  WriterOptions options_;
  // Lock order: mutex_ (the wire buffer and the numbering, held across write()), then Fast
  // DDS's writer mutex; status_mutex_ is a leaf, never held across a Fast DDS call.
  mutable std::mutex mutex_;
  typename WireT::Type wire_;
  std::uint64_t sequence_ = 0;
  mutable std::mutex status_mutex_;
  WriterStatus status_;
};

template <class Msg>
Writer<Msg>::Writer(Participant& participant, WriterOptions options)
    : impl_{std::make_unique<Impl>(participant, std::move(options))} {}
template <class Msg>
Writer<Msg>::~Writer() = default;
template <class Msg>
Writer<Msg>::Writer(Writer&&) noexcept = default;
template <class Msg>
Writer<Msg>& Writer<Msg>::operator=(Writer&&) noexcept = default;
template <class Msg>
bool Writer<Msg>::Write(const Msg& message) noexcept {
  return impl_->Write(message);
}
template <class Msg>
bool Writer<Msg>::Publish(Msg& message) noexcept {
  return impl_->Publish(message);
}
template <class Msg>
WriterStatus Writer<Msg>::Status() const noexcept {
  return impl_->Status();
}
template <class Msg>
int Writer<Msg>::MatchedReaders() const noexcept {
  return impl_->Status().matched_readers;
}

template class Writer<messages::DriverControls>;
template class Writer<messages::EmergencyStop>;
template class Writer<messages::VehicleState>;
template class Writer<messages::Ranges>;
template class Writer<messages::PlatformState>;
template class Writer<messages::Health>;

}  // namespace teleop::dds
