#pragma once
/// @file
/// The three fields every message starts with.

#include <cstdint>

namespace teleop::messages {

/// Key, sequence number and source time of a sample.
/// - `key`: the vehicle id or platform id the sample is about (the DDS instance key), so that
///   several vehicles and simulators can share one domain.
/// - `sequence_number`: per writer and key, +1 per sample; readers reject non-increasing ones.
/// - `source_stamp_ns`: when the writer made the sample, ns since the Unix epoch (UTC,
///   CLOCK_REALTIME: hosts must be time-synchronised for ages across hosts to mean anything).
struct SampleHeader {
  std::uint32_t key = 0;
  std::uint64_t sequence_number = 0;
  std::uint64_t source_stamp_ns = 0;

  constexpr bool operator==(const SampleHeader&) const noexcept = default;
};

}  // namespace teleop::messages
