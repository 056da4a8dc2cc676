// The DBC text: the lines a reader depends on, and the rules DBC tools rely on.
#include "teleop/can/dbc_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace teleop::can {
namespace {

class DbcWriterTest : public ::testing::Test {
 protected:
  std::string dbc_ = WriteDbc(VehicleMessages());
  void ExpectLine(const std::string& text) {
    EXPECT_NE(dbc_.find(text + "\n"), std::string::npos) << "missing: " << text;
  }
};

TEST_F(DbcWriterTest, NodesMessagesAndSignals) {
  ExpectLine("VERSION \"" + std::string(kVehicleProtocolVersion) + "\"");
  ExpectLine("BU_: SLAVE STEER BRAKE DRIVE SENSOR IMU");
  ExpectLine("BO_ 257 SteeringCommand: 5 SLAVE");
  ExpectLine(" SG_ SteeringCommand_crc : 0|8@1+ (1,0) [0|255] \"\" STEER");
  ExpectLine(" SG_ SteeringCommand_alive_counter : 8|4@1+ (1,0) [0|14] \"\" STEER");
  ExpectLine(
      " SG_ SteeringCommand_road_wheel_angle : 16|16@1- (0.0001,0) [-0.55|0.55] \"rad\" STEER");
  ExpectLine(" SG_ BrakeCommand_cable_position : 16|16@1+ (0.00001,0) [0|0.05] \"m\" BRAKE");
  ExpectLine("BO_ 1793 SlaveHeartbeat: 4 SLAVE");
  ExpectLine(
      " SG_ SlaveHeartbeat_uptime : 16|16@1+ (1,0) [0|65535] \"s\" STEER,BRAKE,DRIVE,SENSOR,IMU");
}

TEST_F(DbcWriterTest, AttributesAndValueTables) {
  ExpectLine("BA_ \"GenMsgCycleTime\" BO_ 257 10;");
  ExpectLine("BA_ \"TeleopTimeoutMs\" BO_ 257 50;");
  ExpectLine("BA_ \"TeleopDataId\" BO_ 257 2561;");
  // The standard send types by their index: 0 Cyclic, 7 IfActive.
  ExpectLine("BA_DEF_ BO_  \"GenMsgSendType\" ENUM  \"Cyclic\",\"NotUsed\",\"NotUsed\",\"NotUsed\","
             "\"NotUsed\",\"Cyclic\",\"NotUsed\",\"IfActive\",\"NoMsgSendType\",\"NotUsed\";");
  ExpectLine("BA_ \"GenMsgSendType\" BO_ 129 7;");
  ExpectLine("BA_ \"GenMsgSendType\" BO_ 257 0;");
  ExpectLine("BA_ \"GenSigStartValue\" SG_ 258 BrakeCommand_cable_position 0;");
  ExpectLine("VAL_ 259 DriveCommand_direction 0 \"neutral\" 1 \"forward\" 2 \"reverse\" ;");
  ExpectLine("VAL_ 385 SteeringFeedback_fault 0 \"ok\" 1 \"fault\" ;");
  ExpectLine("VAL_ 258 BrakeCommand_enable 0 \"disabled\" 1 \"enabled\" ;");
  ExpectLine("VAL_ 130 SteeringFault_active_faults 0 \"none\" 1 \"supply_voltage\" 2 "
             "\"overtemperature\" 4 \"overcurrent\" 8 \"sensor\" 16 \"command_timeout\" 32 "
             "\"command_e2e_error\" 64 \"position_error\" 128 \"internal\" ;");
}

TEST_F(DbcWriterTest, NoSendTypeOutsideTheStandardValues) {
  EXPECT_EQ(dbc_.find("OnChangeCyclicWhileActive"), std::string::npos);
}

TEST(DbcSignalNames, AreUniqueAcrossTheFileAndLeaveTheUnitToTheUnitField) {
  std::set<std::string> names;
  for (const MessageSpec& message : VehicleMessages()) {
    for (const SignalSpec& signal : message.signals) {
      const std::string name = DbcSignalName(message, signal);
      SCOPED_TRACE(name);
      EXPECT_TRUE(names.insert(name).second) << "repeated";
      EXPECT_EQ(name.rfind(std::string(message.name) + "_", 0), 0U);
      const std::string_view suffix = UnitSuffix(signal.unit);
      if (!suffix.empty()) {
        // The table's name carries the unit, the DBC's does not.
        EXPECT_TRUE(signal.name.ends_with(suffix));
        EXPECT_FALSE(name.ends_with(suffix));
      }
    }
  }
}

TEST(DbcSignalNames, EveryFlagAndEnumerationHasAValueTable) {
  for (const MessageSpec& message : VehicleMessages()) {
    for (const SignalSpec& signal : message.signals) {
      if (signal.length == 1) {
        EXPECT_EQ(signal.value_names.size(), 2U) << message.name << "." << signal.name;
      }
    }
  }
}

// GenSigStartValue is 0 for every signal: true only while each typed message's defaults
// encode to all-zero bits (apart from the CRC in byte 0).
template <class Message>
void ExpectDefaultsEncodeToZero() {
  const auto frame = Encode(Message{}, 0, 0);
  ASSERT_TRUE(frame.has_value());
  for (std::size_t i = 1; i < frame->dlc; ++i) {
    EXPECT_EQ(frame->data[i], 0U) << "message 0x" << std::hex << frame->id << " byte " << i;
  }
}

TEST(DbcStartValues, TheTypedDefaultsEncodeToZero) {
  ExpectDefaultsEncodeToZero<SteeringCommand>();
  ExpectDefaultsEncodeToZero<BrakeCommand>();
  ExpectDefaultsEncodeToZero<DriveCommand>();
  ExpectDefaultsEncodeToZero<SteeringFeedback>();
  ExpectDefaultsEncodeToZero<BrakeFeedback>();
  ExpectDefaultsEncodeToZero<DriveFeedback>();
  ExpectDefaultsEncodeToZero<BatteryStatus>();
  ExpectDefaultsEncodeToZero<WheelSpeeds>();
  ExpectDefaultsEncodeToZero<ImuSpecificForce>();
  ExpectDefaultsEncodeToZero<ImuAngularRate>();
  ExpectDefaultsEncodeToZero<LaserRange>();
  ExpectDefaultsEncodeToZero<UltrasonicRanges>();
  ExpectDefaultsEncodeToZero<Heartbeat>();
  ExpectDefaultsEncodeToZero<FaultReport>();
}

// The whole text against the committed deploy/can/vehicle.dbc, the file DBC tools and the
// vehicle's ECU suppliers read, reviewed as text; written from a copy of the table in other
// memory, so that neither the table's addresses nor an earlier call can shape the output.
TEST(DbcWriterFile, AWriteFromACopyOfTheTableIsTheCommittedDbc) {
  std::ifstream file{TELEOP_VEHICLE_DBC, std::ios::binary};
  ASSERT_TRUE(file) << "cannot read " << TELEOP_VEHICLE_DBC;
  std::ostringstream committed;
  committed << file.rdbuf();
  ASSERT_FALSE(committed.str().empty());
  const std::vector<MessageSpec> copy(VehicleMessages().begin(), VehicleMessages().end());
  EXPECT_EQ(WriteDbc(copy), committed.str());
}

}  // namespace
}  // namespace teleop::can
