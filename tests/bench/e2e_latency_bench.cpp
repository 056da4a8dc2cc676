// End-to-end latency of the two teleop paths, measured in one run on
// loopback, with a bare Fast DDS ping-pong of the same messages and QoS next to them.
//
//   e2e_latency_bench [--samples N] [--bare-round-trips N] [--domain D] [--check]
//
// Two processes, one Fast DDS participant each (two in one process deadlocked in 2.9.1): this
// one is the master side and starts itself again with `--role vehicle` for the vehicle side.
// Both use the `loopback` profile (UDPv4 on 127.0.0.1 and shared memory) and domain D.
//
// Path 1, operator input sample -> BrakeCommand frame on the slave's CAN bus:
//   master: a 100 Hz thread polls an OperatorInput (the benchmark's: dead-man held, drive,
//   brake pedal alternating 0.30 / 0.31 so that every sample differs) through the real
//   hw::DriverControlsGenerator, which stamps it (source stamp = the moment of the input
//   sample), and writes it with the real teleop::dds::Writer;
//   vehicle: the real slave::DdsDriverControlsSource, observed through the DriverControlsSource
//   seam, feeds the real SlaveController on a 200 Hz PeriodicLoop with the VehicleEmulator on
//   an InProcessCanBus, as teleop-slave --sim --dds runs them: the reader's callback wakes the
//   loop thread, whose SlaveController::OnInput sends the actuator frames at once (within the
//   per-id spacing); an extra port on the bus sees the frames with their bus stamps
//   (CLOCK_REALTIME). A sample is matched by its sequence number to the step (cycle or
//   wake-up) that took it, and to the first BrakeCommand frame written by that step or a
//   later one.
//
// Path 2, vehicle IMU frame (ImuSpecificForce) on the bus -> platform pose setpoint:
//   vehicle: the emulator's IMU frame -> SlaveController reads and decodes it into the vehicle
//   state -> the real SlavePublisher (its thread woken per new IMU frame) -> teleop::dds::Writer;
//   master: the real teleop::dds::Reader -> LatestValue (as teleop-master drive wires it) -> the real
//   DriveLoop on a 1 kHz PeriodicLoop: age check, washout, PlatformController::Step. The
//   pose setpoint is made at the end of the first cycle whose washout used the sample.
//   Matching: the sample's IMU values (six decoded doubles, with sensor noise) equal those
//   the slave decoded from exactly one IMU frame; the cycle that used a sample is found by
//   the vehicle age it reports (transit + time since arrival, which differs by about 10 ms
//   between samples).
//
// The bare ping-pong: DataWriter / DataReader of the same wire types with the same topic
// profiles, echoed by a listener on the other side. Back to back (the pinger spins for the
// echo) before and after the paths; paced during them, one ping every 10 ms from a thread that
// sleeps in between as the apps' threads do: driver_controls from the master side, vehicle_state
// from the vehicle side, each in its path's direction. One-way times are half the round trip,
// and also measured by stamps (source stamp -> the receiving listener), as the paths' DDS
// transit is.
//
// Each path is printed as the full latency and as its stages; "without waits" is the full
// latency minus its waits (on path 1 the loop's wake-up and the frame spacing; on path 2 the
// publisher's wake-up and the master's 1 kHz loop), i.e. DDS transit plus processing. The
// full path has its own targets (p50 and p99, every wait included; path 2 also: each IMU
// frame in exactly one vehicle state). The 1.3x target compares that p50 with half the bare
// back-to-back round trip's p50 (the verdict), and beside it with the other bare figures.
// Samples that do not match are counted and printed, never guessed at. --check makes the exit
// status say whether the matching held (no negative stage, every cycle traced, enough
// samples); it never judges speed.

#include <sys/prctl.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <driver_controlsPubSubTypes.h>
#include <vehicle_statePubSubTypes.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bare_dds.hpp"
#include "teleop/slave/dds_link.hpp"
#include "teleop/master/drive_loop.hpp"
#include "teleop/master/platform_rig.hpp"
#include "subprocess.hpp"
#include "teleop/can/in_process_can_bus.hpp"
#include "teleop/can/vehicle_protocol.hpp"
#include "teleop/core/default_paths.hpp"
#include "teleop/core/latest_value.hpp"
#include "teleop/core/periodic_loop.hpp"
#include "teleop/core/quantile.hpp"
#include "teleop/core/realtime_priority.hpp"
#include "teleop/core/wakeup.hpp"
#include "teleop/dds/clock.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topics.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/master/hw/driver_controls_generator.hpp"
#include "teleop/master/hw/operator_input.hpp"
#include "teleop/master/platform_config.hpp"
#include "teleop/core/run_until.hpp"
#include "teleop/slave/sim/vehicle_emulator.hpp"
#include "teleop/slave/slave_config.hpp"
#include "teleop/slave/slave_controller.hpp"
#include "teleop/vehicle/scenario.hpp"
#include "teleop/vehicle/vehicle_config.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fdds = eprosima::fastdds::dds;
namespace msgs = teleop::messages;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr std::uint32_t kVehicleId = 1;
constexpr std::uint32_t kDefaultDomain = 203;
// Samples of the first second after the operator starts are a warm-up, not measured; samples
// of the last 300 ms may still be in flight when it stops and are not measured either.
constexpr std::int64_t kWarmupNs = 1'000'000'000;
constexpr std::int64_t kTailNs = 300'000'000;
// Room in the record arrays for a run of this long (they are reserved before the loops start,
// so that recording does not allocate on the loop threads).
constexpr double kMaxRunS = 900.0;
constexpr int kMaxMeasureS = 170;

std::int64_t RealtimeNs() noexcept { return static_cast<std::int64_t>(teleop::dds::RealtimeNowNs()); }
std::int64_t MonotonicNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// ---------------------------------------------------------------------------------------------
// The bare Fast DDS ping-pong: DataWriter / DataReader of the same wire types with the QoS of
// the same topic profiles, on topics of their own, echoed by a listener in the other process.

template <class Wire, class PubSub>
struct BareType {
  using WireType = Wire;
  static fdds::Topic* Topic(fdds::DomainParticipant& participant, const std::string& name) {
    return teleop::bench::BareTopic<PubSub>(participant, name);
  }
};
using BareDriverControls = BareType<teleop::msg::DriverControls, teleop::msg::DriverControlsPubSubType>;
using BareVehicleState = BareType<teleop::msg::VehicleState, teleop::msg::VehicleStatePubSubType>;
using teleop::bench::MakeBareReader;
using teleop::bench::MakeBareWriter;

// The pings' arrivals at the echo, stamped as the wrappers stamp a reception (CLOCK_REALTIME
// in the listener, after the take): with the ping's source stamp, a one-way time measured
// like the paths' DDS transit.
struct BareArrival {
  std::uint64_t sequence = 0;
  std::int64_t source_ns = 0;
  std::int64_t arrival_ns = 0;
};
struct BareArrivals {
  std::mutex mutex;  // the listeners of both types, on Fast DDS's threads
  std::vector<BareArrival> list;
};

// One direction pair of a type: on the master the ping writer and the pong reader, on the
// vehicle the ping reader and the pong writer that echoes (recording into `arrivals`).
template <class Bare>
class BareEnd {
 public:
  using Wire = typename Bare::WireType;

  BareEnd(fdds::DomainParticipant& participant, teleop::dds::TopicId id, bool pinger,
          BareArrivals* arrivals, std::string_view variant = "")
      : participant_(participant) {
    listener_.arrivals = arrivals;
    const teleop::dds::TopicInfo& info = teleop::dds::Info(id);
    const std::string base = "bench/e2e/" + std::string{info.short_name} + std::string{variant};
    fdds::Topic* ping = Bare::Topic(participant, base + "/ping");
    fdds::Topic* pong = Bare::Topic(participant, base + "/pong");
    publisher_ = participant.create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant.create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) throw std::runtime_error{"bare publisher"};
    writer_ = MakeBareWriter(*publisher_, pinger ? ping : pong, info.writer_profile);
    listener_.echo_to = pinger ? nullptr : writer_;
    reader_ = MakeBareReader(*subscriber_, pinger ? pong : ping, info.reader_profile, &listener_);
  }
  ~BareEnd() {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
    publisher_->delete_datawriter(writer_);
    participant_.delete_subscriber(subscriber_);
    participant_.delete_publisher(publisher_);
  }
  BareEnd(const BareEnd&) = delete;
  BareEnd& operator=(const BareEnd&) = delete;

  [[nodiscard]] bool Matched() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count > 0;
  }
  // One round trip (pinger only), in us; nullopt when the ping or its echo was lost. The
  // pinger spins for the echo (back to back, as dds_bench does), or sleeps on a condition
  // variable as the apps' threads sleep between their samples (paced).
  struct RoundTrip {
    double round_trip_us = 0.0;
    std::int64_t back_ns = 0;  // the echo's source stamp -> its arrival here
  };
  std::optional<RoundTrip> RoundTripUs(std::uint64_t sequence, bool spin) {
    wire_.vehicle_id(kVehicleId);
    wire_.sequence_number(sequence);
    const auto start = Clock::now();
    wire_.source_stamp_ns(teleop::dds::RealtimeNowNs());
    writer_->write(&wire_);
    const auto deadline = start + 100ms;
    const auto returned = [&] {
      return listener_.last_returned.load(std::memory_order_acquire) == sequence;
    };
    if (spin) {
      while (!returned()) {
        if (Clock::now() > deadline) return std::nullopt;
        std::this_thread::yield();  // spin politely
      }
    } else {
      std::unique_lock lock{listener_.mutex};
      if (!listener_.returned.wait_until(lock, deadline, returned)) return std::nullopt;
    }
    return RoundTrip{std::chrono::duration<double, std::micro>(Clock::now() - start).count(),
                     listener_.last_back_ns.load(std::memory_order_acquire)};
  }

 private:
  struct Listener : fdds::DataReaderListener {
    fdds::DataWriter* echo_to = nullptr;
    BareArrivals* arrivals = nullptr;
    std::atomic<std::uint64_t> last_returned{0};
    std::atomic<std::int64_t> last_back_ns{0};
    std::mutex mutex;
    std::condition_variable returned;
    Wire wire;
    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        if (echo_to != nullptr) {
          // The echo is stamped anew, so that the pinger measures the way back too.
          const std::int64_t arrival_ns = RealtimeNs();
          const auto ping_source_ns = static_cast<std::int64_t>(wire.source_stamp_ns());
          wire.source_stamp_ns(teleop::dds::RealtimeNowNs());
          echo_to->write(&wire);
          if (arrivals != nullptr) {
            const std::lock_guard lock{arrivals->mutex};
            if (arrivals->list.size() < arrivals->list.capacity()) {
              arrivals->list.push_back({wire.sequence_number(), ping_source_ns, arrival_ns});
            }
          }
        } else {
          const std::int64_t arrival_ns = RealtimeNs();
          {
            const std::lock_guard lock{mutex};
            last_back_ns.store(arrival_ns - static_cast<std::int64_t>(wire.source_stamp_ns()),
                               std::memory_order_release);
            last_returned.store(wire.sequence_number(), std::memory_order_release);
          }
          returned.notify_one();
        }
      }
    }
  };

  fdds::DomainParticipant& participant_;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  Listener listener_;
  Wire wire_;
};

struct BarePair {
  BarePair(fdds::DomainParticipant& participant, bool pinger, BareArrivals* arrivals = nullptr)
      : controls(participant, teleop::dds::TopicId::kDriverControls, pinger, arrivals),
        state(participant, teleop::dds::TopicId::kVehicleState, pinger, arrivals) {}
  [[nodiscard]] bool Matched() const { return controls.Matched() && state.Matched(); }
  BareEnd<BareDriverControls> controls;
  BareEnd<BareVehicleState> state;
};

teleop::dds::ParticipantOptions ParticipantOptionsFor(std::uint32_t domain, const char* name) {
  teleop::dds::ParticipantOptions options;  // the loopback profile of the project's file
  options.domain_id = domain;
  options.name = name;
  // As teleop-master drive and teleop-slave run them: below their loops' SCHED_FIFO 80.
  options.thread_priority = teleop::FeederPriority(80);
  return options;
}

// ---------------------------------------------------------------------------------------------
// The vehicle side's records: one per slave cycle, written to a file at the end.

struct StepRecord {
  std::int64_t start_ns = 0;  // loop callback entered (before the emulator's step)
  std::int64_t take_ns = 0;   // the cycle asked the DDS source for the newest controls
  std::int64_t end_ns = 0;    // SlaveController::Step returned (vehicle state made)
  std::uint64_t taken_sequence = 0;  // 0: no new sample this cycle
  std::int64_t taken_source_ns = 0;
  std::int64_t taken_reception_ns = 0;
  bool accepted = false;      // the supervisor accepted the taken sample
  std::int64_t brake_frame_ns = 0;  // the BrakeCommand this cycle wrote (bus stamp), 0: none
  std::int64_t imu_frame_ns = 0;    // the ImuSpecificForce this cycle read (bus stamp), 0: none
  std::array<double, 6> imu{};      // the decoded IMU values after this cycle
};

// The real DDS source, observed: the newest sample each Take returned, and when it was asked.
class RecordingSource final : public teleop::slave::DriverControlsSource {
 public:
  explicit RecordingSource(teleop::slave::DriverControlsSource& inner) : inner_(inner) {}
  void Take(double now_s, teleop::slave::DriverInputs& inputs) noexcept override {
    take_ns_ = RealtimeNs();
    inner_.Take(now_s, inputs);
    if (inputs.count > 0) {
      const teleop::slave::ReceivedDriverControls& sample = inputs.samples[inputs.count - 1];
      sequence_ = sample.controls.header.sequence_number;
      source_ns_ = static_cast<std::int64_t>(sample.controls.header.source_stamp_ns);
      // The source moved the reception stamp into the loop's time base (now_s at the clock's
      // reading take_ns_): moved back, it is the reception stamp again (to ~0.5 us).
      reception_ns_ = take_ns_ + std::llround((sample.receive_time_s - now_s) * 1e9);
    } else {
      sequence_ = 0;
    }
  }
  void Fill(StepRecord& record) const noexcept {
    record.take_ns = take_ns_;
    record.taken_sequence = sequence_;
    record.taken_source_ns = sequence_ != 0 ? source_ns_ : 0;
    record.taken_reception_ns = sequence_ != 0 ? reception_ns_ : 0;
  }

 private:
  teleop::slave::DriverControlsSource& inner_;
  std::int64_t take_ns_ = 0;
  std::uint64_t sequence_ = 0;
  std::int64_t source_ns_ = 0;
  std::int64_t reception_ns_ = 0;
};

// A round trip of the vehicle side's own paced pinger (vehicle_state, path 2's direction).
struct ReversePing {
  std::uint64_t sequence = 0;
  std::int64_t sent_ns = 0;
  std::int64_t round_trip_ns = 0;  // 0: lost
  std::int64_t back_ns = 0;        // master -> vehicle, the echo's way
};

struct VehicleOptions {
  std::uint32_t domain = kDefaultDomain;
  std::filesystem::path records;
  std::filesystem::path scenario;
};

int RunVehicle(const VehicleOptions& options) {
  using namespace teleop;
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // the master side gone: end as on a request
  const slave::SlaveConfig config = slave::LoadSlaveConfig(DefaultConfigPath("slave.yaml"));
  const vehicle::Scenario scenario = vehicle::LoadScenario(options.scenario);

  // The bus as teleop-slave --sim wires it, plus an observer that stamps what crosses it.
  std::shared_ptr<can::InProcessCanBus> bus = can::InProcessCanBus::Create();
  can::InProcessCanPort slave_port = bus->Attach("slave");
  can::InProcessCanPort ecu_port = bus->Attach("ecus");
  can::InProcessCanPort observer = bus->Attach("observer", 1024);
  const std::array filters{can::CanFilter::Standard(can::message_id::kBrakeCommand),
                           can::CanFilter::Standard(can::message_id::kImuSpecificForce)};
  if (observer.SetReceiveFilters(filters) != can::CanStatus::kOk) {
    throw std::runtime_error{"observer filters refused"};
  }
  slave::sim::EmulatorOptions emulator_options;
  emulator_options.vehicle = vehicle::LoadVehicleConfig(DefaultConfigPath("vehicle.yaml"));
  emulator_options.timeout_scale = config.can.timeout_scale;
  slave::sim::VehicleEmulator emulator(emulator_options, scenario, ecu_port);

  teleop::dds::Participant participant{ParticipantOptionsFor(options.domain, "bench-vehicle")};
  BareArrivals arrivals;
  arrivals.list.reserve(200'000);
  BarePair bare{participant.Native(), /*pinger=*/false, &arrivals};
  // vehicle_state pinged from here, every 10 ms by a thread that sleeps between its pings as
  // the SlavePublisher does: the bare twin of path 2's DDS leg; the master echoes.
  BareEnd<BareVehicleState> reverse{participant.Native(), teleop::dds::TopicId::kVehicleState,
                                    /*pinger=*/true, nullptr, "/reverse"};
  Wakeup arrival;  // posted by the readers' callbacks, as in teleop-slave --dds
  slave::DdsDriverControlsSource dds_source(participant, kVehicleId,
                                            config.supervisor.max_command_age_s,
                                            config.can.startup_grace_s, &arrival);
  RecordingSource source(dds_source);
  slave::SlavePublisher publisher(participant, kVehicleId, &dds_source, FeederPriority(80));
  slave::SlaveController controller(config, slave_port, source);

  std::vector<StepRecord> steps;
  steps.reserve(static_cast<std::size_t>(kMaxRunS * config.loop_rate_hz * 3.0));
  std::uint64_t records_dropped = 0;
  // One record per step (a cycle or a fresh input between cycles). Every frame the observer
  // holds at its end crossed the bus during the step: the IMU frame from the emulator's step
  // (read by the controller's step after it), the command from the controller's write.
  const auto finish = [&](StepRecord& record, const slave::SlaveStepResult* result) {
    source.Fill(record);
    record.accepted = result != nullptr && record.taken_sequence != 0 &&
                      result->supervisor.accepted_command &&
                      result->supervisor.accepted_command->sequence_number ==
                          record.taken_sequence;
    can::CanFrame frame;
    while (observer.Receive(frame, 0ns) == can::CanStatus::kOk) {
      const std::int64_t stamp_ns = frame.receive_time.count();
      if (frame.id == can::message_id::kBrakeCommand && record.brake_frame_ns == 0) {
        record.brake_frame_ns = stamp_ns;
      } else if (frame.id == can::message_id::kImuSpecificForce) {
        record.imu_frame_ns = stamp_ns;
      }
    }
    if (result == nullptr && record.brake_frame_ns == 0) return;  // nothing happened
    const slave::MeasuredVehicle& measured = controller.last().measured;
    record.imu = {measured.imu_specific_force.f_x_mps2, measured.imu_specific_force.f_y_mps2,
                  measured.imu_specific_force.f_z_mps2, measured.imu_angular_rate.w_x_radps,
                  measured.imu_angular_rate.w_y_radps, measured.imu_angular_rate.w_z_radps};
    if (steps.size() < steps.capacity()) {
      steps.push_back(record);
    } else {
      ++records_dropped;
    }
  };
  const auto period = std::chrono::nanoseconds{std::llround(1e9 / config.loop_rate_hz)};
  PeriodicLoop loop(
      period,
      [&](double now_s) {
        StepRecord record;
        record.start_ns = RealtimeNs();
        emulator.Step(now_s);
        const slave::SlaveStepResult& result = controller.Step(now_s);
        record.end_ns = RealtimeNs();
        publisher.Offer(result);
        finish(record, &result);
      },
      80, true);  // as teleop-slave runs it
  loop.SetWakeHandler(arrival, [&](double now_s) {
    StepRecord record;
    record.start_ns = RealtimeNs();
    const slave::SlaveStepResult* result = controller.OnInput(now_s);
    record.end_ns = RealtimeNs();
    if (result != nullptr) publisher.Offer(*result);
    finish(record, result);
    return controller.next_wake_s();
  });
  const LoopSetup setup = loop.Start();
  if (!setup.warning.empty()) std::fprintf(stderr, "vehicle: warning: %s\n", setup.warning.c_str());
  std::printf("vehicle: running\n");
  std::fflush(stdout);
  std::vector<ReversePing> reverse_pings;
  reverse_pings.reserve(static_cast<std::size_t>(kMaxRunS * 100.0));
  std::atomic<bool> reverse_stop{false};
  std::thread reverse_thread([&] {
    auto next = Clock::now();
    std::uint64_t sequence = 0;
    while (!reverse_stop.load()) {
      next += 10ms;
      std::this_thread::sleep_until(next);
      if (!reverse.Matched()) continue;
      ReversePing ping;
      ping.sequence = ++sequence;
      ping.sent_ns = RealtimeNs();
      if (const auto trip = reverse.RoundTripUs(sequence, /*spin=*/false)) {
        ping.round_trip_ns = std::llround(trip->round_trip_us * 1e3);
        ping.back_ns = trip->back_ns;
      }
      if (reverse_pings.size() < reverse_pings.capacity()) reverse_pings.push_back(ping);
    }
  });
  (void)WaitForEndOfRun(kMaxRunS);
  reverse_stop.store(true);
  reverse_thread.join();
  loop.Stop();

  std::FILE* file = std::fopen(options.records.c_str(), "w");
  if (file == nullptr) throw std::runtime_error{"cannot write " + options.records.string()};
  for (const StepRecord& r : steps) {
    std::fprintf(file, "%" PRId64 " %" PRId64 " %" PRId64 " %" PRIu64 " %" PRId64 " %" PRId64
                       " %d %" PRId64 " %" PRId64 " %a %a %a %a %a %a\n",
                 r.start_ns, r.take_ns, r.end_ns, r.taken_sequence, r.taken_source_ns,
                 r.taken_reception_ns, r.accepted ? 1 : 0, r.brake_frame_ns, r.imu_frame_ns,
                 r.imu[0], r.imu[1], r.imu[2], r.imu[3], r.imu[4], r.imu[5]);
  }
  {
    const std::lock_guard lock{arrivals.mutex};
    for (const BareArrival& a : arrivals.list) {
      std::fprintf(file, "B %" PRIu64 " %" PRId64 " %" PRId64 "\n", a.sequence, a.source_ns,
                   a.arrival_ns);
    }
  }
  for (const ReversePing& r : reverse_pings) {
    std::fprintf(file, "R %" PRIu64 " %" PRId64 " %" PRId64 " %" PRId64 "\n", r.sequence, r.sent_ns,
                 r.round_trip_ns, r.back_ns);
  }
  const bool written = std::fclose(file) == 0;
  const LoopStatistics stats = loop.Statistics();
  const slave::VehicleIoCounters& io = controller.io().counters();
  std::printf("vehicle: cycles=%" PRIu64 " overruns=%" PRIu64 " cycle_max_s=%.6f wakes=%" PRIu64
              " frames_at_once=%" PRIu64 " held_by_spacing=%" PRIu64
              " can_e2e_errors=%" PRIu64 " records_dropped=%" PRIu64 " states_dropped=%" PRIu64
              " mode=%s\n",
              stats.cycles, stats.overruns, stats.cycle_max_s, stats.wakes,
              io.command_frames_at_once, io.command_frames_held, io.e2e_errors, records_dropped,
              publisher.dropped(), ToString(controller.last().supervisor.mode));
  return written ? 0 : 1;
}

struct VehicleRecords {
  std::vector<StepRecord> steps;
  std::vector<BareArrival> arrivals;
  std::vector<ReversePing> reverse_pings;
};

VehicleRecords ReadVehicleRecords(const std::filesystem::path& path) {
  std::FILE* file = std::fopen(path.c_str(), "r");
  if (file == nullptr) throw std::runtime_error{"cannot read " + path.string()};
  VehicleRecords records;
  char line[512];
  while (std::fgets(line, sizeof line, file) != nullptr) {
    char* end = line;
    const auto next_int = [&end] { return std::strtoll(end, &end, 10); };
    const auto next_double = [&end] { return std::strtod(end, &end); };
    if (line[0] == 'R') {
      end = line + 1;
      ReversePing r;
      r.sequence = static_cast<std::uint64_t>(next_int());
      r.sent_ns = next_int();
      r.round_trip_ns = next_int();
      r.back_ns = next_int();
      records.reverse_pings.push_back(r);
      continue;
    }
    if (line[0] == 'B') {
      end = line + 1;
      BareArrival a;
      a.sequence = static_cast<std::uint64_t>(next_int());
      a.source_ns = next_int();
      a.arrival_ns = next_int();
      records.arrivals.push_back(a);
      continue;
    }
    StepRecord r;
    int accepted = 0;
    r.start_ns = next_int();
    r.take_ns = next_int();
    r.end_ns = next_int();
    r.taken_sequence = static_cast<std::uint64_t>(next_int());
    r.taken_source_ns = next_int();
    r.taken_reception_ns = next_int();
    accepted = static_cast<int>(next_int());
    r.accepted = accepted != 0;
    r.brake_frame_ns = next_int();
    r.imu_frame_ns = next_int();
    for (double& value : r.imu) value = next_double();
    records.steps.push_back(r);
  }
  std::fclose(file);
  return records;
}

// ---------------------------------------------------------------------------------------------
// The master side.

// The benchmark's operator: dead-man held, drive, no throttle, the brake pedal alternating
// between two positions, so that every sample differs from the one before and the vehicle
// stands still.
class BenchOperator final : public teleop::master::hw::OperatorInput {
 public:
  [[nodiscard]] teleop::master::hw::InputResult Poll(double /*now_s*/) noexcept override {
    msgs::DriverControls controls;
    controls.enable = true;
    controls.gear = msgs::Gear::kDrive;
    controls.brake_fraction = (++polls_ % 2 == 0) ? 0.30 : 0.31;
    return controls;
  }

 private:
  std::uint64_t polls_ = 0;
};

// The operator's 100 Hz thread, as teleop-master drive runs its scripted driver.
class OperatorThread {
 public:
  explicit OperatorThread(teleop::dds::Participant& participant)
      : generator_(input_, kVehicleId), writer_(participant) {}
  ~OperatorThread() { Stop(); }
  OperatorThread(const OperatorThread&) = delete;
  OperatorThread& operator=(const OperatorThread&) = delete;
  void Start() {
    thread_ = std::thread([this] {
      auto next = Clock::now();
      while (!stop_.load()) {
        next += teleop::master::hw::kDriverControlsPeriod;
        std::this_thread::sleep_until(next);
        const double now_s = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
        const auto sample = generator_.Step(now_s, teleop::dds::RealtimeNowNs());
        if (writer_.Write(sample.controls)) published_.fetch_add(1);
      }
    });
    // SCHED_FIFO below the loop, as teleop-master drive's driver-controls publisher runs.
    if (const std::string refusal =
            teleop::SetFifoPriority(thread_.native_handle(), teleop::FeederPriority(80));
        !refusal.empty()) {
      std::fprintf(stderr, "warning: SCHED_FIFO not granted to the operator thread (%s)\n",
                   refusal.c_str());
    }
  }
  void Stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  [[nodiscard]] bool Matched() const noexcept { return writer_.MatchedReaders() > 0; }
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(); }

 private:
  BenchOperator input_;
  teleop::master::hw::DriverControlsGenerator generator_;
  teleop::dds::Writer<msgs::DriverControls> writer_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> published_{0};
  std::thread thread_;
};

// A vehicle state as it reached the master (the reader's callback).
struct VehicleRx {
  std::uint64_t writer_sequence = 0;
  std::int64_t source_ns = 0;
  std::int64_t reception_ns = 0;
  std::int64_t age_ns = 0;  // the reader's receiver-judged age on arrival, as the loop uses it
  std::int64_t received_monotonic_ns = 0;
  std::array<double, 6> imu{};
};

// A master cycle that took a new vehicle state.
struct CycleRecord {
  std::int64_t start_ns = 0;  // realtime, callback entered
  std::int64_t end_ns = 0;    // realtime, DriveLoop::Cycle returned: the pose setpoint is made
  double now_s = 0.0;         // the loop time the cycle was given
  double vehicle_age_s = 0.0;
  bool cue_used = false;
};

struct Figures {
  std::vector<double> us;
  void Add(std::int64_t ns) { us.push_back(1e-3 * static_cast<double>(ns)); }
  [[nodiscard]] double Quantile(double q) const {
    std::vector<double> copy = us;
    return teleop::Quantile(copy, q);
  }
  [[nodiscard]] double Min() const { return us.empty() ? 0.0 : *std::min_element(us.begin(), us.end()); }
  [[nodiscard]] double Max() const { return us.empty() ? 0.0 : *std::max_element(us.begin(), us.end()); }
};

void PrintRow(const char* name, const char* includes, const Figures& f) {
  std::printf("| %-30s | %8.1f | %8.1f | %9.1f | %s |\n", name, f.Quantile(0.5), f.Quantile(0.99),
              f.Max(), includes);
}
void PrintHeader() {
  std::printf("| %-30s | %8s | %8s | %9s | %s |\n", "figure (us)", "p50", "p99", "max", "what it includes");
  std::printf("|--------------------------------|----------|----------|-----------|------------------|\n");
}

struct Check {
  bool ok = true;
  void Fail(const std::string& why) {
    ok = false;
    std::printf("CHECK FAILED: %s\n", why.c_str());
  }
};

// Stage figures must not be negative beyond clock-reading order (a stamp on one thread may be
// read a little before the hand-off it stands for, and that thread may be preempted in
// between); a mismatched sample would be off by milliseconds (the 10 ms sample spacing).
constexpr double kNegativeToleranceUs = -50.0;
void CheckNotNegative(Check& check, const char* path, const char* stage, const Figures& f) {
  if (f.Min() < kNegativeToleranceUs) {
    check.Fail(std::string{path} + ": stage '" + stage + "' has a negative value " +
               std::to_string(f.Min()) + " us");
  }
}

// The target: the path without waits at p50 <= 1.3 x the bare one-way p50. The first
// line is the verdict (half the classic back-to-back round trip); the others put it beside the
// bare ping-pong paced as the paths are, and beside one-way times measured by stamps in the
// path's own direction.
struct BareReference {
  double back_to_back_half_us = 0.0;
  double paced_half_us = 0.0;
  double back_to_back_measured_us = 0.0;
  double paced_measured_us = 0.0;
};
void PrintTarget(double path_us, const BareReference& bare) {
  const auto line = [path_us](const char* against, double bare_us, bool verdict) {
    const double ratio = path_us / bare_us;
    std::printf("  %-56s %7.1f / %7.1f = %5.2f%s\n", against, path_us, bare_us, ratio,
                verdict ? (ratio <= 1.3 ? "  -> target met" : "  -> target NOT met") : "");
  };
  std::printf("target: without-waits p50 <= 1.3 x bare one-way p50\n");
  line("vs half the back-to-back round trip:", bare.back_to_back_half_us, true);
  line("vs half the paced round trip:", bare.paced_half_us, false);
  line("vs the measured one way (same direction), back to back:", bare.back_to_back_measured_us, false);
  line("vs the measured one way (same direction), paced:", bare.paced_measured_us, false);
}

// The whole path's targets (every wait included).
void PrintFullTarget(const char* name, const Figures& full, double p50_us, double p99_us) {
  const double p50 = full.Quantile(0.5), p99 = full.Quantile(0.99);
  std::printf("target: %s p50 <= %.0f us, p99 <= %.0f us: p50 %.1f, p99 %.1f  -> %s\n", name,
              p50_us, p99_us, p50, p99,
              p50 <= p50_us && p99 <= p99_us ? "target met" : "target NOT met");
}

struct BareResult {
  Figures round_trip;
  Figures back;  // measured one way, vehicle -> master
  std::uint64_t lost = 0;
  std::vector<std::uint64_t> sequences;  // of the pings sent
  int lost_in_a_row = 0;
};

template <class End>
void BareBlocks(End& end, int round_trips, std::uint64_t& sequence, BareResult& result,
                bool spin = true) {
  for (int i = 0; i < round_trips; ++i) {
    result.sequences.push_back(++sequence);
    if (auto trip = end.RoundTripUs(sequence, spin)) {
      result.round_trip.us.push_back(trip->round_trip_us);
      result.back.Add(trip->back_ns);
      result.lost_in_a_row = 0;
    } else {
      ++result.lost;
      // Best effort on loopback loses a ping now and then; a run of them is a dead echo.
      if (++result.lost_in_a_row == 50) throw std::runtime_error{"the bare echo stopped answering"};
    }
  }
}

// Round trips of both types, alternating in blocks of 100.
void BarePingPong(BarePair& bare, int round_trips, std::uint64_t& sequence, BareResult& controls,
                  BareResult& state) {
  for (int done = 0; done < round_trips; done += 100) {
    const int block = std::min(100, round_trips - done);
    BareBlocks(bare.controls, block, sequence, controls);
    BareBlocks(bare.state, block, sequence, state);
  }
}

struct MasterOptions {
  std::uint32_t domain = kDefaultDomain;
  int samples = 10000;
  int bare_round_trips = 10000;
  bool check = false;
};

template <class Done>
bool WaitUntil(Done done, std::chrono::seconds timeout, teleop::test::Subprocess& child) {
  const auto deadline = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() > deadline) return false;
    child.Drain(20ms);  // keeps the child's pipes from filling
    if (child.Wait(0ms)) throw std::runtime_error{"the vehicle process ended early:\n" + child.Out() + child.Err()};
  }
  return true;
}

int RunMaster(const MasterOptions& options, const std::string& self) {
  using namespace teleop;
  // A watchdog for the whole run: whatever hangs, the benchmark ends by itself (SIGALRM
  // kills this process; the vehicle side follows through PR_SET_PDEATHSIG).
  ::alarm(static_cast<unsigned>(kMaxMeasureS + 120));
  const auto run_start = Clock::now();
  const std::filesystem::path records =
      std::filesystem::temp_directory_path() /
      ("e2e_latency_bench." + std::to_string(::getpid()) + ".records");
  test::Subprocess child({self, "--role", "vehicle", "--domain", std::to_string(options.domain),
                          "--records", records.string(), "--scenario",
                          TELEOP_E2E_SCENARIO});

  const master::PlatformConfig config =
      master::LoadPlatformConfig(DefaultConfigPath("platform.yaml"));
  master::DriveOptions drive_options;
  drive_options.vehicle_id = kVehicleId;

  teleop::dds::Participant participant{ParticipantOptionsFor(options.domain, "bench-master")};
  BarePair bare{participant.Native(), /*pinger=*/true};
  BareArrivals reverse_arrivals;  // the vehicle side's pings of vehicle_state, arriving here
  reverse_arrivals.list.reserve(static_cast<std::size_t>(kMaxRunS * 100.0));
  BareEnd<BareVehicleState> reverse_echo{participant.Native(), teleop::dds::TopicId::kVehicleState,
                                         /*pinger=*/false, &reverse_arrivals, "/reverse"};

  LatestValue<master::VehicleSample> vehicle_in;
  LatestValue<master::LoopSnapshot> snapshots;
  std::mutex rx_mutex;  // Fast DDS may call back from its UDP and SHM threads
  // Vehicle states whose IMU values differ from the previous one's: new IMU frames arriving
  // (a state per frame is the target; a repeat or a skip shows in the counts).
  std::atomic<std::uint64_t> new_imu_states{0};
  std::vector<VehicleRx> received;
  received.reserve(static_cast<std::size_t>(kMaxRunS * 200.0));
  teleop::dds::ReaderOptions reader_options;
  reader_options.key = kVehicleId;
  reader_options.queue_capacity = 0;  // the callback is the hand-off, as in teleop-master drive
  teleop::dds::Reader<msgs::VehicleState> vehicle_reader{
      participant, reader_options, [&](const teleop::dds::Received<msgs::VehicleState>& r) {
        const master::VehicleSample sample{r.message, r.age_ns, MonotonicNs()};
        const std::lock_guard lock{rx_mutex};
        vehicle_in.Write(sample);
        if (received.size() < received.capacity()) {
          VehicleRx rx;
          rx.writer_sequence = r.message.header.sequence_number;
          rx.source_ns = static_cast<std::int64_t>(r.message.header.source_stamp_ns);
          rx.reception_ns = static_cast<std::int64_t>(r.reception_stamp_ns);
          rx.age_ns = r.age_ns;
          rx.received_monotonic_ns = sample.received_monotonic_ns;
          for (std::size_t i = 0; i < 3; ++i) {
            rx.imu[i] = r.message.specific_force_V_mps2[i];
            rx.imu[3 + i] = r.message.angular_rate_V_radps[i];
          }
          if (received.empty() || received.back().imu != rx.imu) new_imu_states.fetch_add(1);
          received.push_back(rx);
        }
      }};
  OperatorThread operator_thread{participant};

  // The simulated platform as `teleop-master drive` builds it, resting 50 mm below home.
  kinematics::PoseVector rest = config.home;
  rest[2] -= 0.05;
  master::PlatformRig rig{config, master::PlatformHardwareConfig{}, rest, false};
  auto drive = std::make_unique<master::DriveLoop>(config, drive_options, rig.drives(),
                                                   rig.potentiometers(), 1, vehicle_in,
                                                   snapshots);
  std::vector<CycleRecord> cycles;
  cycles.reserve(static_cast<std::size_t>(kMaxRunS * 200.0));
  std::atomic<master::PlatformMode> mode{master::PlatformMode::kOff};
  std::uint64_t vehicle_samples_seen = 0;
  master::LoopSnapshot snapshot;
  PeriodicLoop loop{
      std::chrono::nanoseconds{std::llround(config.controller.period_s * 1e9)},
      [&](double now_s) {
        CycleRecord record;
        record.start_ns = RealtimeNs();
        drive->Cycle(now_s);
        record.end_ns = RealtimeNs();
        rig.FinishCycle();
        if (!snapshots.Read(snapshot)) return;
        mode.store(snapshot.mode);
        if (snapshot.vehicle_samples == vehicle_samples_seen) return;
        vehicle_samples_seen = snapshot.vehicle_samples;
        record.now_s = now_s;
        record.vehicle_age_s = snapshot.vehicle_age_s;
        record.cue_used = snapshot.cue_fresh;
        if (cycles.size() < cycles.capacity()) cycles.push_back(record);
      },
      80, true};  // as teleop-master drive runs it
  drive->controller().RequestStart();
  const LoopSetup setup = loop.Start();
  if (!setup.warning.empty()) std::printf("warning: %s\n", setup.warning.c_str());

  const auto rx_count = [&] {
    const std::lock_guard lock{rx_mutex};
    return received.size();
  };
  if (!WaitUntil([&] {
        return bare.Matched() && reverse_echo.Matched() && operator_thread.Matched() &&
               rx_count() > 0;
      },
                 30s, child)) {
    throw std::runtime_error{"no DDS match with the vehicle process within 30 s"};
  }
  if (!WaitUntil([&] { return mode.load() == master::PlatformMode::kParked; }, 30s, child)) {
    throw std::runtime_error{"the platform did not home within 30 s"};
  }
  drive->controller().RequestEngage();
  if (!WaitUntil([&] { return mode.load() == master::PlatformMode::kEngaged; }, 5s, child)) {
    throw std::runtime_error{"the platform did not engage"};
  }

  BareResult bare_controls, bare_state;
  std::uint64_t bare_sequence = 0;
  BarePingPong(bare, options.bare_round_trips / 2, bare_sequence, bare_controls, bare_state);

  // The measurement: the operator drives, the vehicle's IMU cues the platform.
  // It runs until both paths have a few percent more samples than asked for (some do not
  // reach their end, see the counts), or for at most kMaxMeasureS.
  operator_thread.Start();
  // Meanwhile, the bare ping-pong of driver_controls paced as path 1 is: one round trip every
  // 10 ms from a thread that sleeps in between, so that each ping, like each path sample, finds
  // the threads of both processes idle, not warm from the previous one. (vehicle_state's paced
  // twin pings from the vehicle side all along.)
  BareResult paced_controls;
  std::atomic<bool> paced_stop{false};
  std::thread paced([&] {
    auto next = Clock::now();
    while (!paced_stop.load()) {
      next += 10ms;
      std::this_thread::sleep_until(next);
      BareBlocks(bare.controls, 1, bare_sequence, paced_controls, /*spin=*/false);
    }
  });
  const std::int64_t window_start_ns = RealtimeNs() + kWarmupNs;
  (void)WaitUntil([&] { return RealtimeNs() >= window_start_ns; }, 10s, child);
  const std::uint64_t published_at_start = operator_thread.published();
  const std::uint64_t imu_at_start = new_imu_states.load();
  const auto needed = static_cast<std::uint64_t>(1.04 * options.samples) + 40;
  (void)WaitUntil(
      [&] {
        return operator_thread.published() - published_at_start >= needed &&
               new_imu_states.load() - imu_at_start >= needed;
      },
      std::chrono::seconds{kMaxMeasureS}, child);
  const std::int64_t window_end_ns = RealtimeNs() - kTailNs;
  std::this_thread::sleep_for(200ms);  // the last samples through (not synchronisation)
  operator_thread.Stop();
  paced_stop.store(true);
  paced.join();
  const std::uint64_t published = operator_thread.published();

  BarePingPong(bare, options.bare_round_trips - options.bare_round_trips / 2, bare_sequence,
               bare_controls, bare_state);

  ::kill(child.Pid(), SIGTERM);
  const std::optional<int> child_code = child.Wait(30s);
  loop.Stop();
  if (!child_code || *child_code != 0) {
    throw std::runtime_error{"the vehicle process failed:\n" + child.Out() + child.Err()};
  }
  const VehicleRecords vehicle_records = ReadVehicleRecords(records);
  const std::vector<StepRecord>& steps = vehicle_records.steps;
  std::filesystem::remove(records);
  std::vector<VehicleRx> rx;
  {
    const std::lock_guard lock{rx_mutex};
    rx = received;
  }
  const LoopStatistics master_stats = loop.Statistics();

  Check check;
  std::printf("e2e_latency_bench: loopback profile (UDPv4 127.0.0.1 + SHM), domain %u, two "
              "processes, one participant each; times in us, CLOCK_REALTIME stamps of one host\n",
              options.domain);
  std::printf("%s", child.Out().c_str());
  std::printf("master: cycles=%" PRIu64 " overruns=%" PRIu64 " cycle_max_s=%.6f%s\n",
              master_stats.cycles, master_stats.overruns, master_stats.cycle_max_s,
              setup.realtime_priority ? " SCHED_FIFO" : " (no SCHED_FIFO)");

  // ---- bare ping-pong -------------------------------------------------------------------------
  std::printf("\nBare Fast DDS ping-pong: bare DataWriter/DataReader of the same wire types and "
              "topic QoS profiles (best effort, keep last 1, deadline, liveliness), echoed by a "
              "listener on the other side, loops running. Back to back: pinged from the master "
              "side, half before and half after the paths, the pinger spinning for the echo. "
              "Paced: every 10 ms during the paths, as their samples come, the pinger sleeping as "
              "the apps' threads do; driver_controls from the master side (path 1's direction), "
              "vehicle_state from the vehicle side (path 2's).\n");
  std::printf("| %-30s | %8s | %8s | %9s | %s |\n", "bare (us)", "p50", "p99", "max", "what it is");
  std::printf("|--------------------------------|----------|----------|-----------|------------------|\n");
  struct BareFigures {
    Figures round_trip, out, back;
    std::uint64_t lost = 0;
  };
  const auto print_bare = [](const char* name, const char* out, const char* back,
                             const BareFigures& f) {
    Figures half;
    for (double us : f.round_trip.us) half.us.push_back(0.5 * us);
    std::printf("| %-30s | %8.1f | %8.1f | %9.1f | round trip, %zu samples, %" PRIu64 " lost |\n",
                name, f.round_trip.Quantile(0.5), f.round_trip.Quantile(0.99), f.round_trip.Max(),
                f.round_trip.us.size(), f.lost);
    std::printf("| %-30s | %8.1f | %8.1f | %9.1f | half the round trip |\n", "  one way", half.Quantile(0.5),
                half.Quantile(0.99), half.Max());
    std::printf("| %-30s | %8.1f | %8.1f | %9.1f | %s: source stamp -> the other side's listener |\n",
                "  one way, measured ping", f.out.Quantile(0.5), f.out.Quantile(0.99), f.out.Max(), out);
    std::printf("| %-30s | %8.1f | %8.1f | %9.1f | %s: the echo's source stamp -> the pinger's listener |\n",
                "  one way, measured echo", f.back.Quantile(0.5), f.back.Quantile(0.99), f.back.Max(), back);
    return half.Quantile(0.5);
  };
  // Pings from here: the way out is measured at the vehicle side's echo.
  std::map<std::uint64_t, const BareArrival*> arrival_of;
  for (const BareArrival& a : vehicle_records.arrivals) arrival_of.emplace(a.sequence, &a);
  const auto from_master = [&arrival_of](const BareResult& r) {
    BareFigures f;
    f.round_trip = r.round_trip;
    f.back = r.back;
    f.lost = r.lost;
    for (std::uint64_t sequence : r.sequences) {
      const auto it = arrival_of.find(sequence);
      if (it != arrival_of.end()) f.out.Add(it->second->arrival_ns - it->second->source_ns);
    }
    return f;
  };
  // Pings from the vehicle side during the measurement: the way out is measured here.
  BareFigures reverse;
  {
    const std::lock_guard lock{reverse_arrivals.mutex};
    std::map<std::uint64_t, const BareArrival*> reverse_arrival_of;
    for (const BareArrival& a : reverse_arrivals.list) reverse_arrival_of.emplace(a.sequence, &a);
    for (const ReversePing& ping : vehicle_records.reverse_pings) {
      if (ping.sent_ns < window_start_ns || ping.sent_ns > window_end_ns) continue;
      if (ping.round_trip_ns == 0) {
        ++reverse.lost;
        continue;
      }
      reverse.round_trip.Add(ping.round_trip_ns);
      reverse.back.Add(ping.back_ns);
      const auto it = reverse_arrival_of.find(ping.sequence);
      if (it != reverse_arrival_of.end()) reverse.out.Add(it->second->arrival_ns - it->second->source_ns);
    }
  }
  const BareFigures hot_controls = from_master(bare_controls);
  const BareFigures hot_state = from_master(bare_state);
  const BareFigures paced_controls_figures = from_master(paced_controls);
  const double hot_controls_half = print_bare("driver_controls, back to back", "master -> vehicle", "vehicle -> master", hot_controls);
  const double hot_state_half = print_bare("vehicle_state, back to back", "master -> vehicle", "vehicle -> master", hot_state);
  const double paced_controls_half = print_bare("driver_controls, paced", "master -> vehicle", "vehicle -> master", paced_controls_figures);
  const double reverse_half = print_bare("vehicle_state, paced (vehicle)", "vehicle -> master", "master -> vehicle", reverse);
  // Path 1 runs master -> vehicle (the pings' way out from here), path 2 vehicle -> master
  // (the echo's way back of the master's pings, the way out of the vehicle side's).
  const BareReference path1_bare{hot_controls_half, paced_controls_half,
                                 hot_controls.out.Quantile(0.5), paced_controls_figures.out.Quantile(0.5)};
  const BareReference path2_bare{hot_state_half, reverse_half, hot_state.back.Quantile(0.5),
                                 reverse.out.Quantile(0.5)};

  // ---- path 1 ---------------------------------------------------------------------------------
  {
    Figures full, transit, wait_cycle, wait_can, processing, no_waits;
    std::uint64_t at_once = 0;
    std::uint64_t in_window = 0, taken = 0, rejected = 0, no_frame = 0;
    std::map<std::uint64_t, std::size_t> step_of;  // sequence -> the cycle that took it
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (steps[i].taken_sequence != 0) step_of.emplace(steps[i].taken_sequence, i);
    }
    // Samples are numbered from 1; the window is by source stamp, which only the taken ones
    // carry here: a sample is in the window when its neighbours' stamps say so (100 Hz).
    std::uint64_t first_seq = 0, last_seq = 0;
    for (const StepRecord& s : steps) {
      if (s.taken_sequence == 0) continue;
      if (s.taken_source_ns >= window_start_ns && first_seq == 0) first_seq = s.taken_sequence;
      if (s.taken_source_ns <= window_end_ns) last_seq = s.taken_sequence;
    }
    for (std::uint64_t seq = first_seq; first_seq != 0 && seq <= last_seq; ++seq) {
      ++in_window;
      const auto it = step_of.find(seq);
      if (it == step_of.end()) continue;
      ++taken;
      const StepRecord& accept = steps[it->second];
      if (!accept.accepted) {
        ++rejected;
        continue;
      }
      std::size_t j = it->second;
      while (j < steps.size() && steps[j].brake_frame_ns == 0) ++j;
      if (j == steps.size()) {
        ++no_frame;
        continue;
      }
      const StepRecord& send = steps[j];
      if (j == it->second) ++at_once;
      full.Add(send.brake_frame_ns - accept.taken_source_ns);
      transit.Add(accept.taken_reception_ns - accept.taken_source_ns);
      wait_cycle.Add(accept.take_ns - accept.taken_reception_ns);
      wait_can.Add(send.take_ns - accept.take_ns);
      processing.Add(send.brake_frame_ns - send.take_ns);
      no_waits.Add((accept.taken_reception_ns - accept.taken_source_ns) +
                   (send.brake_frame_ns - send.take_ns));
    }
    std::printf("\nPath 1: operator input sample -> BrakeCommand frame on the slave's CAN bus "
                "(driver_controls, published at 100 Hz)\n");
    PrintHeader();
    PrintRow("full", "input sample (its source stamp) -> frame's bus stamp: all below", full);
    PrintRow("  DDS transit", "source stamp -> reception stamp (Writer, SHM/UDP, Reader)", transit);
    PrintRow("  wait: slave loop takes it", "reception -> the loop's step takes it (its wake-up, or a cycle)", wait_cycle);
    PrintRow("  wait: frame spacing", "that step -> the step that sends the command (min spacing per id)", wait_can);
    PrintRow("  slave processing", "the sending step's take -> its frame on the bus", processing);
    PrintRow("without waits", "DDS transit + slave processing", no_waits);
    std::printf("frames sent by the step that took the sample: %" PRIu64 " of %zu\n", at_once,
                full.us.size());
    PrintFullTarget("path 1 full", full, 1000.0, 3000.0);
    std::printf("samples: published %" PRIu64 ", in the window %" PRIu64 ", taken by a cycle %" PRIu64
                ", not taken (lost in DDS or superseded in the reader's queue) %" PRIu64
                ", rejected by the supervisor %" PRIu64 ", no frame after %" PRIu64
                ", matched %zu\n",
                published, in_window, taken, in_window - taken, rejected, no_frame, full.us.size());
    PrintTarget(no_waits.Quantile(0.5), path1_bare);
    const std::array<std::pair<const char*, const Figures*>, 5> stages{
        {{"full", &full}, {"DDS transit", &transit}, {"wait: 200 Hz cycle", &wait_cycle},
         {"wait: CAN cycle", &wait_can}, {"slave processing", &processing}}};
    for (const auto& [name, f] : stages) CheckNotNegative(check, "path 1", name, *f);
    if (full.us.size() < static_cast<std::size_t>(options.samples)) {
      check.Fail("path 1: " + std::to_string(full.us.size()) + " matched samples, fewer than " +
                 std::to_string(options.samples));
    }
  }

  // ---- path 2 ---------------------------------------------------------------------------------
  {
    // The IMU frames the slave read, by their decoded values.
    std::map<std::array<double, 6>, std::vector<std::size_t>> frame_steps;
    std::uint64_t frames_in_window = 0, duplicate_values = 0;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (steps[i].imu_frame_ns == 0) continue;
      auto& list = frame_steps[steps[i].imu];
      if (!list.empty()) ++duplicate_values;
      list.push_back(i);
    }
    // Each cycle that took a sample: which sample (by the age it reports), which frame.
    std::vector<std::int64_t> first_setpoint_ns(steps.size(), 0);
    std::vector<std::size_t> rx_of_step(steps.size(), 0);
    std::vector<std::size_t> cycle_of_step(steps.size(), 0);
    std::uint64_t cycles_unmatched = 0, samples_without_frame = 0, cycles_without_cue = 0;
    std::size_t r = 0;
    for (std::size_t c = 0; c < cycles.size(); ++c) {
      const CycleRecord& cycle = cycles[c];
      // Only the window's cycles count as unmatched: before it the vehicle may not have sent
      // an IMU frame yet (zeros), after it the run is ending.
      const bool in_window = cycle.start_ns >= window_start_ns && cycle.start_ns <= window_end_ns;
      if (!cycle.cue_used) {
        ++cycles_without_cue;
        continue;
      }
      // The sample taken: one that arrived before the cycle ended whose age, computed as the
      // loop does, is the one it reported.
      std::optional<std::size_t> found;
      for (std::size_t k = r; k < rx.size() && rx[k].reception_ns <= cycle.end_ns + 1'000'000; ++k) {
        const double transit_s = 1e-9 * static_cast<double>(rx[k].age_ns);
        const double since_s = cycle.now_s - 1e-9 * static_cast<double>(rx[k].received_monotonic_ns);
        const double age_s = std::max(transit_s, 0.0) + std::max(since_s, 0.0);
        if (std::abs(age_s - cycle.vehicle_age_s) < 1e-6) found = k;
      }
      if (!found) {
        if (in_window) ++cycles_unmatched;
        continue;
      }
      r = *found;
      const auto frames = frame_steps.find(rx[*found].imu);
      std::optional<std::size_t> step;
      if (frames != frame_steps.end()) {
        for (std::size_t i : frames->second) {
          if (steps[i].end_ns <= rx[*found].source_ns) step = i;  // the newest before publishing
        }
      }
      if (!step) {
        if (in_window) ++samples_without_frame;
        continue;
      }
      if (first_setpoint_ns[*step] == 0) {
        first_setpoint_ns[*step] = cycle.end_ns;
        rx_of_step[*step] = *found;
        cycle_of_step[*step] = c;
      }
    }
    Figures full, slave_processing, wait_publisher, transit, wait_loop, master_processing, no_waits;
    std::uint64_t frames_not_reaching = 0;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const StepRecord& s = steps[i];
      if (s.imu_frame_ns == 0 || s.imu_frame_ns < window_start_ns || s.imu_frame_ns > window_end_ns) {
        continue;
      }
      ++frames_in_window;
      if (first_setpoint_ns[i] == 0) {
        ++frames_not_reaching;
        continue;
      }
      const VehicleRx& v = rx[rx_of_step[i]];
      const CycleRecord& cycle = cycles[cycle_of_step[i]];
      full.Add(cycle.end_ns - s.imu_frame_ns);
      slave_processing.Add(s.end_ns - s.imu_frame_ns);
      wait_publisher.Add(v.source_ns - s.end_ns);
      transit.Add(v.reception_ns - v.source_ns);
      wait_loop.Add(cycle.start_ns - v.reception_ns);
      master_processing.Add(cycle.end_ns - cycle.start_ns);
      no_waits.Add((s.end_ns - s.imu_frame_ns) + (v.reception_ns - v.source_ns) +
                   (cycle.end_ns - cycle.start_ns));
    }
    std::uint64_t writer_gaps = 0;
    for (std::size_t k = 1; k < rx.size(); ++k) {
      if (rx[k].writer_sequence > rx[k - 1].writer_sequence + 1) {
        writer_gaps += rx[k].writer_sequence - rx[k - 1].writer_sequence - 1;
      }
    }
    std::printf("\nPath 2: vehicle IMU frame (ImuSpecificForce) on the bus -> platform pose "
                "setpoint (vehicle_state, published per decoded IMU frame)\n");
    PrintHeader();
    PrintRow("full", "frame's bus stamp -> end of the master cycle that made the setpoint: all below", full);
    PrintRow("  slave processing", "frame -> the slave's cycle has decoded it into the vehicle state", slave_processing);
    PrintRow("  wait: publisher", "-> the woken publisher thread writes it (source stamp)", wait_publisher);
    PrintRow("  DDS transit", "source stamp -> reception stamp (Writer, SHM/UDP, Reader)", transit);
    PrintRow("  wait: 1 kHz loop", "reception -> the master's cycle starts (sampling wait)", wait_loop);
    PrintRow("  master processing", "the cycle: age check, washout, PlatformController::Step, plant", master_processing);
    PrintRow("without waits", "slave processing + DDS transit + master processing", no_waits);
    std::printf("IMU frames: in the window %" PRIu64 ", matched %zu, not reaching a setpoint "
                "(skipped by the publisher, lost in DDS or superseded) %" PRIu64
                "; vehicle states received %zu, writer-sequence gaps (lost) %" PRIu64
                ", states without a frame %" PRIu64 ", cycles unmatched %" PRIu64
                ", repeated IMU values %" PRIu64 "\n",
                frames_in_window, full.us.size(), frames_not_reaching, rx.size(), writer_gaps, samples_without_frame,
                cycles_unmatched, duplicate_values);
    PrintFullTarget("path 2 full", full, 1500.0, 3000.0);
    // Each IMU frame of the window on its way to the master: the vehicle states that carry
    // its values (exactly one is the target).
    std::map<std::array<double, 6>, int> states_of;
    for (const VehicleRx& v : rx) ++states_of[v.imu];
    std::uint64_t frames_once = 0, frames_never = 0, frames_twice = 0;
    for (const StepRecord& s : steps) {
      if (s.imu_frame_ns < window_start_ns || s.imu_frame_ns > window_end_ns) continue;
      const auto it = states_of.find(s.imu);
      const int n = it == states_of.end() ? 0 : it->second;
      if (n == 0) ++frames_never;
      else if (n == 1) ++frames_once;
      else ++frames_twice;
    }
    std::printf("IMU frames reaching the master in a vehicle state: once %" PRIu64 ", never (skipped "
                "or lost) %" PRIu64 ", more than once %" PRIu64 "  -> %s\n",
                frames_once, frames_never, frames_twice,
                frames_never == 0 && frames_twice == 0 ? "target met" : "target NOT met");
    PrintTarget(no_waits.Quantile(0.5), path2_bare);
    const std::array<std::pair<const char*, const Figures*>, 6> stages{
        {{"full", &full}, {"slave processing", &slave_processing},
         {"wait: publisher", &wait_publisher}, {"DDS transit", &transit},
         {"wait: loop", &wait_loop}, {"master processing", &master_processing}}};
    for (const auto& [name, f] : stages) CheckNotNegative(check, "path 2", name, *f);
    if (full.us.size() < static_cast<std::size_t>(options.samples)) {
      check.Fail("path 2: " + std::to_string(full.us.size()) + " matched samples, fewer than " +
                 std::to_string(options.samples));
    }
    if (cycles_unmatched != 0 || samples_without_frame != 0) {
      check.Fail("path 2: cycles or states that match nothing");
    }
  }
  std::printf("\nrun time %.1f s\n",
              std::chrono::duration<double>(Clock::now() - run_start).count());
  return options.check && !check.ok ? 1 : 0;
}

int ParseInt(const char* text, const char* what) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < 1 || value > 10'000'000) {
    throw std::invalid_argument{std::string{what} + " takes a positive integer, not '" + text + "'"};
  }
  return static_cast<int>(value);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string role = "master";
    MasterOptions master;
    VehicleOptions vehicle;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      const auto value = [&]() -> const char* {
        if (i + 1 >= argc) throw std::invalid_argument{arg + " needs a value"};
        return argv[++i];
      };
      if (arg == "--samples") master.samples = ParseInt(value(), "--samples");
      else if (arg == "--bare-round-trips") master.bare_round_trips = ParseInt(value(), "--bare-round-trips");
      else if (arg == "--domain") master.domain = vehicle.domain = static_cast<std::uint32_t>(ParseInt(value(), "--domain"));
      else if (arg == "--check") master.check = true;
      else if (arg == "--role") role = value();
      else if (arg == "--records") vehicle.records = value();
      else if (arg == "--scenario") vehicle.scenario = value();
      else throw std::invalid_argument{"unknown argument " + arg +
                                       " (usage: e2e_latency_bench [--samples N] "
                                       "[--bare-round-trips N] [--domain D] [--check])"};
    }
    if (role == "vehicle") {
      teleop::BlockTerminationSignals();  // before any thread starts
      return RunVehicle(vehicle);
    }
    if (role != "master") throw std::invalid_argument{"--role is master or vehicle"};
    return RunMaster(master, std::filesystem::read_symlink("/proc/self/exe").string());
  } catch (const std::exception& error) {
    std::fprintf(stderr, "e2e_latency_bench: %s\n", error.what());
    return 2;
  }
}
