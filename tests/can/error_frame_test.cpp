// Decoding of SocketCAN error frames into controller states (pure; runs without CAN).
#include <linux/can/error.h>

#include <gtest/gtest.h>

#include <array>

#include "teleop/can/socket_can_port.hpp"

namespace teleop::can {
namespace {

std::array<std::uint8_t, 8> Data(std::uint8_t controller = 0) {
  std::array<std::uint8_t, 8> data{};
  data[1] = controller;
  return data;
}

TEST(CountErrorClasses, EachClassNamedInTheErrorIdIsCountedOnce) {
  CanErrorClassCounts counts;
  CountErrorClasses(CAN_ERR_PROT | CAN_ERR_ACK, counts);
  CountErrorClasses(CAN_ERR_CRTL | CAN_ERR_CNT, counts);
  CountErrorClasses(CAN_ERR_BUSOFF, counts);
  CountErrorClasses(CAN_ERR_RESTARTED, counts);
  CountErrorClasses(CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_TRX | CAN_ERR_BUSERROR, counts);
  CountErrorClasses(CAN_ERR_PROT, counts);
  EXPECT_EQ(counts.protocol, 2U);
  EXPECT_EQ(counts.no_ack, 1U);
  EXPECT_EQ(counts.controller, 1U);
  EXPECT_EQ(counts.bus_off, 1U);
  EXPECT_EQ(counts.restarted, 1U);
  EXPECT_EQ(counts.tx_timeout, 1U);
  EXPECT_EQ(counts.lost_arbitration, 1U);
  EXPECT_EQ(counts.transceiver, 1U);
  EXPECT_EQ(counts.bus_error, 1U);
}

TEST(DecodeErrorFrame, BusOff) {
  const auto info = DecodeErrorFrame(CAN_ERR_BUSOFF, Data(), CanBusState::kErrorPassive);
  EXPECT_TRUE(info.bus_off);
  EXPECT_EQ(info.state, CanBusState::kBusOff);
}

TEST(DecodeErrorFrame, ControllerPassiveAndWarning) {
  EXPECT_EQ(DecodeErrorFrame(CAN_ERR_CRTL, Data(CAN_ERR_CRTL_TX_PASSIVE), CanBusState::kErrorActive)
                .state,
            CanBusState::kErrorPassive);
  EXPECT_EQ(DecodeErrorFrame(CAN_ERR_CRTL, Data(CAN_ERR_CRTL_RX_PASSIVE), CanBusState::kErrorActive)
                .state,
            CanBusState::kErrorPassive);
  EXPECT_EQ(DecodeErrorFrame(CAN_ERR_CRTL, Data(CAN_ERR_CRTL_RX_WARNING), CanBusState::kErrorActive)
                .state,
            CanBusState::kErrorWarning);
  EXPECT_EQ(
      DecodeErrorFrame(CAN_ERR_CRTL, Data(CAN_ERR_CRTL_ACTIVE), CanBusState::kErrorPassive).state,
      CanBusState::kErrorActive);
}

TEST(DecodeErrorFrame, RestartedReturnsToErrorActive) {
  const auto info = DecodeErrorFrame(CAN_ERR_RESTARTED, Data(), CanBusState::kBusOff);
  EXPECT_TRUE(info.restarted);
  EXPECT_EQ(info.state, CanBusState::kErrorActive);
}

TEST(DecodeErrorFrame, BusErrorsKeepTheStateAndCarryCounters) {
  std::array<std::uint8_t, 8> data = Data();
  data[6] = 97;
  data[7] = 3;
  const auto info =
      DecodeErrorFrame(CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_CNT, data, CanBusState::kErrorWarning);
  EXPECT_TRUE(info.bus_error);
  EXPECT_EQ(info.state, CanBusState::kErrorWarning);
  EXPECT_EQ(info.tx_error_count, 97);
  EXPECT_EQ(info.rx_error_count, 3);
}

TEST(DecodeErrorFrame, ControllerOverflow) {
  const auto info =
      DecodeErrorFrame(CAN_ERR_CRTL, Data(CAN_ERR_CRTL_RX_OVERFLOW), CanBusState::kErrorActive);
  EXPECT_TRUE(info.controller_overflow);
  EXPECT_EQ(info.state, CanBusState::kErrorActive);
}

}  // namespace
}  // namespace teleop::can
