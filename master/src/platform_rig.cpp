#include "teleop/master/platform_rig.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <thread>

#include "teleop/can/socket_can_port.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/master/hw/can_adc_potentiometers.hpp"
#include "teleop/master/hw/canopen_leg_drives.hpp"
#include "teleop/master/hw/iio_potentiometers.hpp"
#include "teleop/master/platform_setup.hpp"

namespace teleop::master {
namespace {

std::chrono::nanoseconds MonotonicNow() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return std::chrono::seconds{now.tv_sec} + std::chrono::nanoseconds{now.tv_nsec};
}

std::string Hex3(unsigned value) {
  char text[16];
  std::snprintf(text, sizeof text, "%03X", value);
  return text;
}

}  // namespace

PlatformConfig ConfigForHardware(const PlatformConfig& base,
                                 const PlatformHardwareConfig& hardware) {
  PlatformConfig config = base;
  if (hardware.drives == DrivesKind::kCanopen) {
    config.controller.period_s =
        std::chrono::duration<double>(hardware.canopen.sync_period).count();
  }
  return config;
}

// The SocketCAN ports: the drives' buses, and the ADC module's own socket on its bus.
struct PlatformRig::Can {
  std::vector<std::unique_ptr<can::SocketCanPort>> ports;
  std::unique_ptr<can::SocketCanPort> adc_port;
  unsigned adc_node = 0;
  hw::CanAdcPotentiometers* adc = nullptr;
};

PlatformRig::PlatformRig(const PlatformConfig& config, const PlatformHardwareConfig& hardware,
                         const kinematics::PoseVector& rest_pose, bool ideal_sensors)
    : period_s_(config.controller.period_s), potentiometers_kind_(hardware.potentiometers) {
  if (hardware.drives == DrivesKind::kSimulated) {
    plant_ = std::make_unique<hw::SimulatedPlatform>(
        MakeSimulatedPlatformConfig(config, rest_pose, ideal_sensors));
    drives_ = plant_.get();
  } else {
    can_ = std::make_unique<Can>();
    for (const std::string& name : hardware.can_interfaces) {
      can_->ports.push_back(std::make_unique<can::SocketCanPort>(name));
    }
    std::vector<can::CanPort*> buses;
    for (const auto& port : can_->ports) {
      buses.push_back(port.get());
    }
    hw::CanopenLegDrivesConfig drives_config = hardware.canopen;
    drives_config.encoder_resolution_m = config.encoder.LegResolution_m(config.drive);
    drives_config.rated_thrust_n = config.drive.RatedThrust_n();
    canopen_ = std::make_unique<hw::CanopenLegDrives>(drives_config, buses,
                                                      [] { return MonotonicNow(); });
    drives_ = canopen_.get();
  }
  switch (hardware.potentiometers) {
    case PotentiometersKind::kSimulated:
      potentiometers_ = plant_.get();
      potentiometers_name_ = "the simulated potentiometers";
      break;
    case PotentiometersKind::kCanopenAdc: {
      if (!can_) {
        throw SetupError(
            "the CANopen ADC module is on the drives' bus: it needs drives: canopen");
      }
      // The module's PDOs arrive on a socket of their own on the same interface.
      can_->adc_port =
          std::make_unique<can::SocketCanPort>(hardware.can_interfaces[hardware.adc_bus]);
      hw::CanAdcConfig adc = hardware.adc;
      adc.adc_bits = config.potentiometer_sensing.adc_bits;
      adc.min_length_m = config.potentiometers.min_length_m;
      adc.max_length_m = config.potentiometers.max_length_m;
      can_->adc_node = adc.node_id;
      auto module = std::make_unique<hw::CanAdcPotentiometers>(adc, *can_->adc_port);
      can_->adc = module.get();
      external_potentiometers_ = std::move(module);
      potentiometers_name_ = "potentiometer ADC (node " + std::to_string(adc.node_id) +
                             "): TPDO2 0x" + Hex3(0x280 + adc.node_id) + ", TPDO3 0x" +
                             Hex3(0x380 + adc.node_id);
      break;
    }
    case PotentiometersKind::kIio: {
      auto iio = std::make_unique<hw::IioPotentiometers>(hardware.iio, hardware.iio_sysfs_root);
      iio_ = iio.get();
      external_potentiometers_ = std::move(iio);
      potentiometers_name_ = "IIO potentiometers (" + hardware.iio_config_file.string() +
                             ", under " + hardware.iio_sysfs_root.string() + ")";
      break;
    }
  }
  if (external_potentiometers_) {
    potentiometers_ = external_potentiometers_.get();
  }
}

PlatformRig::~PlatformRig() = default;

void PlatformRig::Start(std::ostream& log) {
  if (canopen_) {
    canopen_->Start();
    log << "canopen: six drives operational, SYNC every " << period_s_ * 1000 << " ms"
        << std::endl;
  }
  if (!external_potentiometers_) {
    return;
  }
  // Cycles as the loop will run them (the ADC module answers the SYNC), until all six
  // channels have read valid once.
  hw::LegDriveFeedbacks feedback{};
  hw::PotentiometerReading reading;
  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(period_s_));
  const auto limit = MonotonicNow() + std::chrono::seconds{2};
  bool all_valid = false;
  while (!all_valid && MonotonicNow() < limit) {
    drives_->Read(feedback);
    potentiometers_->Read(reading);
    all_valid = std::all_of(reading.valid.begin(), reading.valid.end(), [](bool v) { return v; });
    FinishCycle();
    std::this_thread::sleep_for(period);
  }
  if (!all_valid) {
    std::string why = potentiometers_name_ + ": no valid reading of all six channels within 2 s";
    if (can_ && can_->adc != nullptr) {
      why += " of the first SYNC (" + std::to_string(can_->adc->readings()) +
             " complete readings received)";
    }
    for (const std::string& fault : Faults()) {
      why += "; " + fault;
    }
    if (iio_ != nullptr) {
      throw hw::IioSetupError(why);
    }
    throw hw::CanopenSetupError(why);
  }
}

void PlatformRig::FinishCycle() noexcept {
  if (plant_) {
    plant_->Advance(period_s_);
  }
  if (canopen_) {
    canopen_->FinishCycle();
  }
}

int PlatformRig::enable_grace_cycles() const noexcept {
  // A CiA 402 drive's power state machine walks three transitions, each answered at the next
  // SYNC; with room for late statuswords: 0.1 s.
  return canopen_ ? std::max(4, static_cast<int>(std::ceil(0.1 / period_s_))) : 1;
}

std::vector<std::string> PlatformRig::Faults() const {
  std::vector<std::string> faults;
  if (canopen_) {
    for (std::size_t leg = 0; leg < kLegCount; ++leg) {
      if (std::string text = canopen_->DescribeFault(leg); !text.empty()) {
        faults.push_back(std::move(text));
      }
    }
  }
  if (iio_ != nullptr) {
    for (int leg = 0; leg < static_cast<int>(kLegCount); ++leg) {
      if (iio_->status(leg) != hw::IioChannelStatus::kOk) {
        faults.push_back(iio_->DescribeChannel(leg));
      }
    }
  }
  return faults;
}

}  // namespace teleop::master
