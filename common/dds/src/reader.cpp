#include "teleop/dds/reader.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <algorithm>
#include <array>
#include <map>
#include <mutex>
#include <utility>

#include "participant_impl.hpp"
#include "register_types.hpp"
#include "teleop/core/spsc_queue.hpp"
#include "teleop/dds/wire.hpp"

namespace teleop::dds {

namespace fdds = eprosima::fastdds::dds;

std::chrono::nanoseconds DefaultMaxAge(TopicId topic) noexcept {
  switch (topic) {
    case TopicId::kEmergencyStop:
    case TopicId::kHealth:
      return std::chrono::nanoseconds{0};
    case TopicId::kRanges:
      return std::chrono::milliseconds{500};
    default:
      return std::chrono::milliseconds{250};
  }
}

template <class Msg>
class Reader<Msg>::Impl final : public fdds::DataReaderListener {
 public:
  using WireT = internal::Wire<Msg>;

  Impl(Participant& participant, ReaderOptions options, Callback on_sample)
      : participant_{participant.GetImpl()},
        options_{std::move(options)},
        on_sample_{std::move(on_sample)},
        queue_{options_.queue_capacity},
        max_age_ns_{options_.max_age.value_or(DefaultMaxAge(TopicOf<Msg>::kId)).count()} {
    internal::RegisterWireTypes();
    const TopicInfo& info = Info(TopicOf<Msg>::kId);
    const std::string profile =
        options_.profile.empty() ? std::string{info.reader_profile} : options_.profile;
    fdds::Topic& topic = participant_.GetTopic(std::string{info.topic_name},
                                               fdds::TypeSupport{new typename WireT::PubSub()});
    fdds::Subscriber& subscriber = participant_.GetSubscriber();
    fdds::DataReaderQos qos;
    if (subscriber.get_datareader_qos_from_profile(profile, qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw SetupError{"no data_reader profile \"" + profile + "\" in " +
                       participant_.Options().profiles_file.string()};
    }
    reader_ = subscriber.create_datareader(&topic, qos, this, fdds::StatusMask::all());
    if (reader_ == nullptr) {
      throw SetupError{"cannot create the DDS reader of " + std::string{info.topic_name} +
                       " from " + participant_.Where(profile) +
                       participant_.RefusalHint("subscribe to", std::string{info.topic_name})};
    }
  }

  ~Impl() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      participant_.GetSubscriber().delete_datareader(reader_);
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  bool TryTake(Received<Msg>& out) noexcept { return queue_.TryPop(out); }
  bool TryTakeLatest(Received<Msg>& out) noexcept {
    bool any = false;
    while (queue_.TryPop(out)) any = true;
    return any;
  }
  ReaderStatus Status() const noexcept {
    const std::lock_guard lock{status_mutex_};
    return status_;
  }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    // One thread at a time converts into the shared wire buffer and feeds the queue.
    std::unique_lock lock{mutex_};
    while (reader->take_next_sample(&wire_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) {
        continue;  // a dispose or unregister notification, no data
      }
      Received<Msg> received;
      received.reception_stamp_ns = options_.clock();
      received.verdict = WireT::FromWire(wire_, received.message);
      {
        const std::lock_guard status_lock{status_mutex_};
        ++status_.received;
        if (options_.key.has_value() && received.message.header.key != *options_.key) {
          ++status_.filtered_by_key;
          continue;
        }
        CheckSequenceAndAge(info, received);
        ++status_.by_verdict[static_cast<std::size_t>(received.verdict)];
        const bool valid = received.verdict == SampleVerdict::kValid;
        if (valid) ++status_.accepted;
        if (!valid && !options_.deliver_invalid) {
          continue;
        }
        if (queue_.Enabled() && !queue_.TryPush(received)) {
          ++status_.dropped_queue_full;
        }
      }
      if (on_sample_) {
        lock.unlock();
        on_sample_(received);
        lock.lock();
      }
    }
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& info) override {
    Report({info.current_count_change >= 0 ? EventKind::kMatched : EventKind::kUnmatched,
            info.current_count, 0},
           [&](ReaderStatus& s) { s.matched_writers = info.current_count; });
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& info) override {
    Report({EventKind::kDeadlineMissed, static_cast<std::int32_t>(info.total_count), 0}, [&](ReaderStatus& s) {
      s.deadline_missed = static_cast<std::uint64_t>(info.total_count);
    });
  }
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& info) override {
    if (info.not_alive_count_change > 0) {
      Report({EventKind::kLivelinessLost, info.alive_count, 0}, [&](ReaderStatus& s) {
        s.alive_writers = info.alive_count;
        s.liveliness_lost += static_cast<std::uint64_t>(info.not_alive_count_change);
      });
    } else if (info.alive_count_change > 0) {
      Report({EventKind::kLivelinessRegained, info.alive_count, 0},
             [&](ReaderStatus& s) { s.alive_writers = info.alive_count; });
    } else {
      const std::lock_guard lock{status_mutex_};
      status_.alive_writers = info.alive_count;
    }
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& info) override {
    const auto policy = static_cast<std::uint32_t>(info.last_policy_id);
    Report({EventKind::kIncompatibleQos, static_cast<std::int32_t>(info.total_count), policy}, [&](ReaderStatus& s) {
      s.incompatible_qos = static_cast<std::uint64_t>(info.total_count);
      s.last_incompatible_policy = policy;
    });
  }
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& info) override {
    Report({EventKind::kSampleLost, static_cast<std::int32_t>(info.total_count), 0}, [&](ReaderStatus& s) {
      s.samples_lost = static_cast<std::uint64_t>(info.total_count);
    });
  }

 private:
  using WriterKey = std::pair<WriterGuid, std::uint32_t>;
  struct WriterState {
    std::uint64_t last_sequence = 0;
    TransitAgeEstimator transit;
  };

  // Per writer and key, sequence numbers must increase. A restarted writer is a new writer
  // (new GUID), so its numbering may start again from 1. The age is judged per writer too:
  // each writer's clock may differ from ours by its own offset.
  void CheckSequenceAndAge(const fdds::SampleInfo& info, Received<Msg>& received) {
    WriterKey key;
    const eprosima::fastrtps::rtps::octet* handle = info.publication_handle.value;
    std::copy_n(handle, key.first.size(), key.first.begin());
    key.second = WireT::Key(wire_);
    received.writer = key.first;
    if (writers_.size() > 1024) {
      writers_.clear();  // bounded: stale writers are forgotten
    }
    auto [it, inserted] = writers_.try_emplace(key);
    WriterState& writer = it->second;
    received.age_ns = writer.transit.Age(received.message.header.source_stamp_ns,
                                         received.reception_stamp_ns, max_age_ns_);
    const std::uint64_t sequence = received.message.header.sequence_number;
    if (!inserted && sequence <= writer.last_sequence) {
      if (received.verdict == SampleVerdict::kValid) {
        received.verdict = SampleVerdict::kSequenceNotIncreasing;
      }
      return;
    }
    writer.last_sequence = sequence;
    if (received.verdict == SampleVerdict::kValid && max_age_ns_ != 0 &&
        received.age_ns > max_age_ns_) {
      received.verdict = SampleVerdict::kStale;
    }
  }

  // Fast DDS calls the listener holding its DataReader's mutex (deadline, liveliness), which
  // take_next_sample() takes too: the listener must not wait for mutex_, held across the
  // take in on_data_available; it takes only status_mutex_.
  template <class Update>
  void Report(const Event& event, Update update) {
    {
      const std::lock_guard lock{status_mutex_};
      update(status_);
    }
    if (options_.on_event) options_.on_event(event);
  }

  Participant::Impl& participant_;
  ReaderOptions options_;
  Callback on_sample_;
  SpscQueue<Received<Msg>> queue_;
  std::int64_t max_age_ns_;
  fdds::DataReader* reader_ = nullptr;
  // Lock order: mutex_ (the wire buffer, the sequence check and the queue's producer side,
  // held across take_next_sample()), then Fast DDS's reader mutex; status_mutex_ is a leaf,
  // never held across a Fast DDS call.
  mutable std::mutex mutex_;
  typename WireT::Type wire_;
  std::map<WriterKey, WriterState> writers_;
  mutable std::mutex status_mutex_;
  ReaderStatus status_;
};

template <class Msg>
Reader<Msg>::Reader(Participant& participant, ReaderOptions options, Callback on_sample)
    : impl_{std::make_unique<Impl>(participant, std::move(options), std::move(on_sample))} {}
template <class Msg>
Reader<Msg>::~Reader() = default;
template <class Msg>
Reader<Msg>::Reader(Reader&&) noexcept = default;
template <class Msg>
Reader<Msg>& Reader<Msg>::operator=(Reader&&) noexcept = default;
template <class Msg>
bool Reader<Msg>::TryTake(Received<Msg>& out) noexcept {
  return impl_->TryTake(out);
}
template <class Msg>
bool Reader<Msg>::TryTakeLatest(Received<Msg>& out) noexcept {
  return impl_->TryTakeLatest(out);
}
template <class Msg>
ReaderStatus Reader<Msg>::Status() const noexcept {
  return impl_->Status();
}

template class Reader<messages::DriverControls>;
template class Reader<messages::EmergencyStop>;
template class Reader<messages::VehicleState>;
template class Reader<messages::Ranges>;
template class Reader<messages::PlatformState>;
template class Reader<messages::Health>;

}  // namespace teleop::dds
