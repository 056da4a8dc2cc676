// can_port_probe: a small command-line user of SocketCanPort for the shell-level tests that
// run it beside can-utils inside user-mode Linux.
//   can_port_probe receive IFACE COUNT TIMEOUT_MS   print "ready", then COUNT events, one a
//                                                   line: "ID#DATA" for a frame, "status S" for
//                                                   a bus-off / error-passive report; exit 1 on
//                                                   a timeout or an error
//   can_port_probe send IFACE ID#DATA...            send each frame (candump's compact form)
//   can_port_probe candump-log IFACE COUNT TIMEOUT_MS [ID#R[DLC]...]
//                                                   print "ready", then COUNT received frames
//                                                   as CandumpLogLine prints them with the
//                                                   kernel's stamps, then each remote frame
//                                                   given (the port never receives those) at
//                                                   time 0
//   can_port_probe steering IFACE COUNT TIMEOUT_MS  print "ready", then for COUNT steering
//                                                   commands the E2E verdict, one a line:
//                                                   "ID#DATA e2e=STATUS error=ERROR|none"
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>

#include "teleop/can/candump_log.hpp"
#include "teleop/can/socket_can_port.hpp"
#include "teleop/can/vehicle_protocol.hpp"

namespace {

using teleop::can::CanFrame;
using teleop::can::CanStatus;

bool ParseFrame(std::string_view text, CanFrame& frame) {
  const std::size_t hash = text.find('#');
  if (hash == std::string_view::npos || hash == 0) {
    return false;
  }
  const std::string id(text.substr(0, hash));
  const std::string_view data = text.substr(hash + 1);
  if (data.size() % 2 != 0 || data.size() > 16) {
    return false;
  }
  frame = CanFrame{};
  frame.extended = id.size() == 8;
  frame.id = static_cast<std::uint32_t>(std::stoul(id, nullptr, 16));
  frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < frame.dlc; ++i) {
    frame.data[i] =
        static_cast<std::uint8_t>(std::stoul(std::string(data.substr(2 * i, 2)), nullptr, 16));
  }
  return frame.IsValid();
}

// Receives one frame into `frame`; false (the status said on stderr) for anything else.
bool ReceiveFrame(teleop::can::CanPort& port, CanFrame& frame, std::chrono::milliseconds timeout) {
  const CanStatus status = port.Receive(frame, timeout);
  if (status != CanStatus::kOk) {
    std::cerr << "can_port_probe: " << teleop::can::ToString(status) << "\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string_view mode = argc > 1 ? argv[1] : "";
    if (mode == "receive" && argc == 5) {
      teleop::can::SocketCanPort port(argv[2]);
      const int count = std::stoi(argv[3]);
      const std::chrono::milliseconds timeout{std::stol(argv[4])};
      std::cout << "ready" << std::endl;
      for (int i = 0; i < count;) {
        CanFrame frame;
        const CanStatus status = port.Receive(frame, timeout);
        if (status == CanStatus::kOk) {
          std::cout << teleop::can::ToCandumpString(frame) << std::endl;
          ++i;
        } else if (status == CanStatus::kBusOff || status == CanStatus::kErrorPassive) {
          std::cout << "status " << teleop::can::ToString(status) << std::endl;
          ++i;
        } else {
          std::cerr << "can_port_probe: " << teleop::can::ToString(status) << "\n";
          return 1;
        }
      }
      return 0;
    }
    if (mode == "candump-log" && argc >= 5) {
      teleop::can::SocketCanPort port(argv[2]);
      const int count = std::stoi(argv[3]);
      const std::chrono::milliseconds timeout{std::stol(argv[4])};
      std::cout << "ready" << std::endl;
      for (int i = 0; i < count; ++i) {
        CanFrame frame;
        if (!ReceiveFrame(port, frame, timeout)) return 1;
        std::cout << teleop::can::CandumpLogLine(frame, argv[2], frame.receive_time) << std::endl;
      }
      for (int i = 5; i < argc; ++i) {
        const std::string_view text = argv[i];
        const std::size_t mark = text.find("#R");
        CanFrame frame;
        if (mark == std::string_view::npos || !ParseFrame(std::string(text.substr(0, mark + 1)), frame)) {
          std::cerr << "can_port_probe: not a remote frame: " << text << "\n";
          return 2;
        }
        const std::string_view dlc = text.substr(mark + 2);
        frame.dlc = static_cast<std::uint8_t>(dlc.empty() ? 0 : std::stoi(std::string(dlc)));
        std::cout << teleop::can::CandumpLogLine(frame, argv[2], std::chrono::nanoseconds{0}, true)
                  << std::endl;
      }
      return 0;
    }
    if (mode == "steering" && argc == 5) {
      teleop::can::SocketCanPort port(
          argv[2], {.filters = {teleop::can::CanFilter::Standard(
                        teleop::can::message_id::kSteeringCommand)}});
      const int count = std::stoi(argv[3]);
      const std::chrono::milliseconds timeout{std::stol(argv[4])};
      teleop::can::E2eReceiver receiver =
          teleop::can::MakeE2eReceiver(teleop::can::message_id::kSteeringCommand);
      // cansend's hand-made frames carry their CRCs in epoch 0.
      teleop::can::FreshnessReceiver freshness(0);
      std::cout << "ready" << std::endl;
      for (int i = 0; i < count; ++i) {
        CanFrame frame;
        if (!ReceiveFrame(port, frame, timeout)) return 1;
        const auto checked =
            teleop::can::DecodeChecked<teleop::can::SteeringCommand>(frame, receiver, freshness);
        std::cout << teleop::can::ToCandumpString(frame)
                  << " e2e=" << teleop::can::ToString(checked.e2e) << " error="
                  << (checked.error ? teleop::can::ToString(*checked.error) : "none")
                  << std::endl;
      }
      return 0;
    }
    if (mode == "send" && argc >= 4) {
      teleop::can::SocketCanPort port(argv[2]);
      for (int i = 3; i < argc; ++i) {
        CanFrame frame;
        if (!ParseFrame(argv[i], frame)) {
          std::cerr << "can_port_probe: not a frame: " << argv[i] << "\n";
          return 2;
        }
        const CanStatus status = port.Send(frame);
        if (status != CanStatus::kOk) {
          std::cerr << "can_port_probe: send: " << teleop::can::ToString(status) << "\n";
          return 1;
        }
      }
      return 0;
    }
    std::cerr << "usage: can_port_probe receive|steering|candump-log IFACE COUNT TIMEOUT_MS | "
                 "send IFACE ID#DATA...\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "can_port_probe: " << error.what() << "\n";
    return 1;
  }
}
