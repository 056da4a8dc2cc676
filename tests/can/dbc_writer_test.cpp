// The DBC text: the lines a reader depends on.
#include "teleop/can/dbc_writer.hpp"

#include <gtest/gtest.h>

#include <string>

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
  ExpectLine("BU_: SLAVE STEER BRAKE DRIVE SENSOR IMU");
  ExpectLine("BO_ 257 SteeringCommand: 5 SLAVE");
  ExpectLine(" SG_ crc : 0|8@1+ (1,0) [0|255] \"\" STEER");
  ExpectLine(" SG_ alive_counter : 8|4@1+ (1,0) [0|14] \"\" STEER");
  ExpectLine(" SG_ road_wheel_angle_rad : 16|16@1- (0.0001,0) [-0.55|0.55] \"rad\" STEER");
  ExpectLine(" SG_ cable_position_m : 16|16@1+ (0.00001,0) [0|0.05] \"m\" BRAKE");
  ExpectLine("BO_ 1793 SlaveHeartbeat: 4 SLAVE");
  ExpectLine(" SG_ uptime_s : 16|16@1+ (1,0) [0|65535] \"s\" STEER,BRAKE,DRIVE,SENSOR,IMU");
}

TEST_F(DbcWriterTest, AttributesAndValueTables) {
  ExpectLine("BA_ \"GenMsgCycleTime\" BO_ 257 10;");
  ExpectLine("BA_ \"TeleopTimeoutMs\" BO_ 257 50;");
  ExpectLine("BA_ \"TeleopDataId\" BO_ 257 2561;");
  ExpectLine("BA_ \"GenMsgSendType\" BO_ 129 1;");
  ExpectLine("VAL_ 259 direction 0 \"neutral\" 1 \"forward\" 2 \"reverse\" ;");
}

TEST_F(DbcWriterTest, IsDeterministic) { EXPECT_EQ(dbc_, WriteDbc(VehicleMessages())); }

}  // namespace
}  // namespace teleop::can
