// can_dbc_crosscheck_sender IFACE LOG: sends a fixed sequence of every vehicle message through
// SocketCanPort and writes, one JSON object a line, what our own codec reads back from each
// frame it sent (as the slave's log would): {"id": 257, "alive_counter": 5, "signals": {...}}.
// dbc_crosscheck.py then decodes candump's recording of the same bus with the DBC through
// python3-canmatrix and python3-can and must find the same values. The field-to-signal names
// below are written out by hand on purpose: they check the DBC's names too (the DBC's signal
// is "<Message>_<name>"; its unit is in the unit field, not in the name).
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "teleop/can/socket_can_port.hpp"
#include "teleop/can/vehicle_protocol.hpp"

namespace {

using namespace teleop::can;  // a test program: brevity wins here
using teleop::DriveDirection;
using teleop::WheelSpeeds;

using Signals = std::map<std::string, double>;

double B(bool flag) { return flag ? 1.0 : 0.0; }
template <class Enum>
double N(Enum value) {
  return static_cast<double>(static_cast<unsigned>(value));
}

Signals Named(const SteeringCommand& m) {
  return {{"enable", B(m.enable)},
          {"road_wheel_angle", m.road_wheel_angle_rad},
          {"max_rate", m.max_rate_radps}};
}
Signals Named(const BrakeCommand& m) {
  return {{"enable", B(m.enable)},
          {"emergency_brake", B(m.emergency_brake)},
          {"cable_position", m.cable_position_m}};
}
Signals Named(const DriveCommand& m) {
  return {{"enable", B(m.enable)},
          {"direction", N(m.direction)},
          {"accelerator", m.accelerator},
          {"speed_limit", m.speed_limit_mps}};
}
Signals Named(const SteeringFeedback& m) {
  return {{"enabled", B(m.enabled)},
          {"fault", B(m.fault)},
          {"road_wheel_angle", m.road_wheel_angle_rad},
          {"motor_current", m.motor_current_a}};
}
Signals Named(const BrakeFeedback& m) {
  return {{"enabled", B(m.enabled)},
          {"fault", B(m.fault)},
          {"cable_position", m.cable_position_m},
          {"motor_current", m.motor_current_a}};
}
Signals Named(const DriveFeedback& m) {
  return {{"enabled", B(m.enabled)},
          {"fault", B(m.fault)},
          {"direction", N(m.direction)},
          {"motor_speed", m.motor_speed_radps},
          {"motor_current", m.motor_current_a}};
}
Signals Named(const BatteryStatus& m) {
  return {{"voltage", m.voltage_v},
          {"current", m.current_a},
          {"state_of_charge", m.state_of_charge}};
}
Signals Named(const WheelSpeeds& m) {
  return {{"front_left", m.front_left_mps},
          {"front_right", m.front_right_mps},
          {"rear_left", m.rear_left_mps},
          {"rear_right", m.rear_right_mps}};
}
Signals Named(const ImuSpecificForce& m) {
  return {{"valid", B(m.valid)}, {"f_x", m.f_x_mps2}, {"f_y", m.f_y_mps2},
          {"f_z", m.f_z_mps2}};
}
Signals Named(const ImuAngularRate& m) {
  return {{"valid", B(m.valid)}, {"w_x", m.w_x_radps}, {"w_y", m.w_y_radps},
          {"w_z", m.w_z_radps}};
}
Signals Named(const LaserRange& m) {
  return {{"forward_valid", B(m.forward.valid)}, {"forward_range", m.forward.range_m}};
}
Signals Named(const UltrasonicRanges& m) {
  return {{"front_left_valid", B(m.front_left.valid)},
          {"front_left_range", m.front_left.range_m},
          {"front_right_valid", B(m.front_right.valid)},
          {"front_right_range", m.front_right.range_m},
          {"rear_left_valid", B(m.rear_left.valid)},
          {"rear_left_range", m.rear_left.range_m},
          {"rear_right_valid", B(m.rear_right.valid)},
          {"rear_right_range", m.rear_right.range_m}};
}
Signals Named(const Heartbeat& m) {
  return {{"ecu_state", N(m.state)}, {"uptime", m.uptime_s}};
}
Signals Named(const FaultReport& m) {
  return {{"severity", N(m.severity)},
          {"active_faults", static_cast<double>(m.active_faults)},
          {"fault_code", static_cast<double>(m.fault_code)}};
}

class Run {
 public:
  Run(const char* interface_name, const char* log_path) : port_(interface_name), log_(log_path) {}

  // Encodes, sends, decodes our own frame and logs what we read.
  template <class Message>
  void Send(const Message& message) {
    const FreshnessSender::Stamp stamp = freshness_.Next(0);
    const auto frame = Encode(message, stamp.counter, stamp.epoch);
    if (!frame) {
      throw std::runtime_error("cannot encode: " + std::string(ToString(frame.error())));
    }
    CanStatus status = port_.Send(*frame);
    while (status == CanStatus::kWouldBlock) {
      status = port_.Send(*frame);  // vcan's queue is full for a moment: retry
    }
    if (status != CanStatus::kOk) {
      throw std::runtime_error("send: " + std::string(ToString(status)));
    }
    const auto decoded = Decode<Message>(*frame, stamp.epoch);
    if (!decoded) {
      throw std::runtime_error("cannot decode our own frame");
    }
    log_ << "{\"id\": " << frame->id << ", \"alive_counter\": " << unsigned{decoded->counter}
         << ", \"epoch\": " << unsigned{stamp.epoch} << ", \"crc\": " << unsigned{frame->data[0]}
         << ", \"signals\": {";
    const char* separator = "";
    for (const auto& [name, value] : Named(decoded->message)) {
      log_ << separator << "\"" << name << "\": " << std::setprecision(17) << value;
      separator = ", ";
    }
    log_ << "}}\n";
    ++sent_;
  }
  [[nodiscard]] int sent() const { return sent_; }
  bool ok() { return log_.flush().good(); }

 private:
  SocketCanPort port_;
  std::ofstream log_;
  // One counter for the run is enough: each message's frame is checked alone. The epoch starts
  // near the wrap, so that the run crosses it.
  FreshnessSender freshness_{250};
  int sent_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: can_dbc_crosscheck_sender IFACE LOG\n";
    return 2;
  }
  try {
    Run run(argv[1], argv[2]);
    // A deterministic sequence that covers signs, extremes, flags and enumerations.
    for (int k = 0; k < 20; ++k) {
      const double s = (k % 2 == 0 ? 1.0 : -1.0) * k / 19.0;  // -1 .. 1
      const double u = k / 19.0;                              // 0 .. 1
      run.Send(SteeringCommand{k % 3 != 0, 0.55 * s, 2.0 * u});
      run.Send(BrakeCommand{k % 2 == 0, k == 7, 0.05 * u});
      run.Send(DriveCommand{k > 2, static_cast<DriveDirection>(k % 3), u, 6.0 * u});
      run.Send(SteeringFeedback{true, k == 5, 0.6 * s, 50.0 * s});
      run.Send(BrakeFeedback{k % 2 == 1, false, 0.06 * u, -50.0 * s});
      run.Send(DriveFeedback{true, k == 11, static_cast<DriveDirection>((k + 1) % 3), 400.0 * s,
                             300.0 * s});
      run.Send(BatteryStatus{70.0 * u, 300.0 * s, u});
      run.Send(WheelSpeeds{8.0 * s, 5.46 * u, -3.3 * s, 0.005 * k});
      run.Send(ImuSpecificForce{k != 4, 30.0 * s, -2.5 * u, 9.80665});
      run.Send(ImuAngularRate{true, 6.5 * s, -0.123 * u, 1.0 * s});
      run.Send(LaserRange{{k % 4 != 0, 60.0 * u}});
      run.Send(UltrasonicRanges{{true, 0.2 + 4.8 * u}, {k % 2 == 0, 5.0 * u},
                                {k % 3 == 0, 2.5}, {false, 0.0}});
      const Ecu ecu = kAllEcus[static_cast<std::size_t>(k) % kAllEcus.size()];
      run.Send(Heartbeat{ecu, static_cast<EcuState>(k % 5), 3000.0 * k});
      run.Send(FaultReport{ecu, static_cast<FaultSeverity>(k % 4),
                           k == 0 ? 0U : (1U << static_cast<unsigned>(k % 32)) | 0x80U,
                           static_cast<std::uint16_t>(1000 * k)});
    }
    if (!run.ok()) {
      std::cerr << "can_dbc_crosscheck_sender: cannot write the log\n";
      return 1;
    }
    std::cout << "sent " << run.sent() << " frames\n";
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "can_dbc_crosscheck_sender: " << error.what() << "\n";
    return 1;
  }
}
