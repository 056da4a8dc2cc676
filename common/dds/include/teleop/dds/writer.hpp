#pragma once
/// @file
/// A typed DDS writer: takes a plain message struct, converts it to the wire type, writes it.

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "teleop/dds/participant.hpp"
#include "teleop/dds/status.hpp"
#include "teleop/dds/topics.hpp"

namespace teleop::dds {

struct WriterOptions {
  /// The data_writer profile; empty: the topic's own ("<short_name>.writer").
  std::string profile;
  /// Called on a Fast DDS thread for every matching and QoS event. Must not block.
  std::function<void(const Event&)> on_event;
};

/// Writes one message type on its topic (see TopicOf). Move-only; destroy before its
/// Participant. Writing is thread-safe, but belongs on a publisher thread, not the loop
/// thread (STYLE point 8).
template <class Msg>
class Writer {
 public:
  /// Throws SetupError if the profile is unknown or the writer cannot be created.
  explicit Writer(Participant& participant, WriterOptions options = {});
  ~Writer();
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Writes `message` exactly as given (header included). Returns false if Fast DDS refused
  /// the sample (counted in WriterStatus::write_errors). Does not allocate.
  bool Write(const Msg& message) noexcept;
  /// Stamps `message.header` with the next sequence number of this writer and the current
  /// source time, then writes it. `message.header.key` is the caller's.
  bool Publish(Msg& message) noexcept;

  [[nodiscard]] WriterStatus Status() const noexcept;
  /// The number of matched readers right now.
  [[nodiscard]] int MatchedReaders() const noexcept;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

extern template class Writer<messages::DriverControls>;
extern template class Writer<messages::EmergencyStop>;
extern template class Writer<messages::VehicleState>;
extern template class Writer<messages::Ranges>;
extern template class Writer<messages::PlatformState>;
extern template class Writer<messages::Health>;

}  // namespace teleop::dds
