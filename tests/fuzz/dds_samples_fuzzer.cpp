// The DDS receive path of every topic (common/dds): serialized CDR as another vendor's writer
// may send it -> the generated wire type -> the domain message with its range checks
// (teleop/dds/wire.hpp), and the recorder's DescribeSerialized. Byte 0 picks the topic (TopicId,
// mod 6); the rest is the sample: the 4-byte encapsulation header, then the CDR body.
// Checked: DescribeSerialized accepts exactly the samples that decode; a sample judged valid
// stays valid through a conversion back to the wire, serialization and a second reception.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

#include "teleop/core/demand.hpp"
#include "teleop/dds/serialized.hpp"
#include "teleop/dds/topics.hpp"
#include "teleop/dds/wire.hpp"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using teleop::dds::SampleVerdict;
using teleop::dds::TopicId;

constexpr std::size_t kTopicCount = teleop::dds::kTopics.size();

// The domain message of a wire trait.
template <class WireT>
struct DomainOf;
template <class Message>
struct DomainOf<teleop::dds::internal::Wire<Message>> {
  using Type = Message;
};

template <class WireT>
bool Deserialize(std::span<const std::uint8_t> cdr, typename WireT::Type& out) {
  typename WireT::PubSub type;
  SerializedPayload_t payload{static_cast<std::uint32_t>(cdr.size())};
  if (!cdr.empty()) std::memcpy(payload.data, cdr.data(), cdr.size());
  payload.length = static_cast<std::uint32_t>(cdr.size());
  return type.deserialize(&payload, &out);
}

template <class WireT, class Domain>
void CheckTopic(TopicId topic, std::span<const std::uint8_t> cdr) {
  teleop::dds::SerializedSample described;
  const bool describes = teleop::dds::DescribeSerialized(topic, cdr, described);

  typename WireT::Type wire;
  const bool decodes = cdr.size() >= 4 && Deserialize<WireT>(cdr, wire);
  TELEOP_DEMAND(describes == decodes, "DescribeSerialized and the reader disagree on a sample");
  if (!decodes) return;
  TELEOP_DEMAND(described.sequence_number == wire.sequence_number(),
                "DescribeSerialized reads another sequence number");

  Domain message{};
  if (WireT::FromWire(wire, message) != SampleVerdict::kValid) return;

  typename WireT::Type again;
  WireT::ToWire(message, again);
  typename WireT::PubSub type;
  SerializedPayload_t payload{type.m_typeSize};
  TELEOP_DEMAND(type.serialize(&again, &payload), "a valid sample does not serialize");
  typename WireT::Type received;
  TELEOP_DEMAND(Deserialize<WireT>(std::span{payload.data, payload.length}, received),
                "a serialized valid sample does not deserialize");
  Domain round_trip{};
  TELEOP_DEMAND(WireT::FromWire(received, round_trip) == SampleVerdict::kValid,
                "a valid sample is invalid after a round trip over the wire");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto topic = static_cast<TopicId>(data[0] % kTopicCount);
  const std::span<const std::uint8_t> cdr{data + 1, size - 1};
  teleop::dds::internal::WithWire(topic, [&]<class WireT>(std::type_identity<WireT>) {
    CheckTopic<WireT, typename DomainOf<WireT>::Type>(topic, cdr);
  });
  return 0;
}
