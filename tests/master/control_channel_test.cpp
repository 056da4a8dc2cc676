// The drive's local control channel (control_channel.hpp): the command parser and the answer
// format alone, then the socket between two threads of this test (a temporary path).

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "scratch_dir.hpp"
#include "teleop/master/control_channel.hpp"
#include "teleop/core/unique_fd.hpp"
#include "teleop/core/setup_error.hpp"

namespace teleop::master {
namespace {

TEST(ParseControlCommand, TheCommandsAndTheirSpellings) {
  EXPECT_EQ(ParseControlCommand("estop engage").value(), ControlCommand::kEstopEngage);
  EXPECT_EQ(ParseControlCommand("  estop   release\n").value(), ControlCommand::kEstopRelease);
  EXPECT_EQ(ParseControlCommand("estop status").value(), ControlCommand::kEstopStatus);
  EXPECT_EQ(ParseControlCommand("estop reset").value(), ControlCommand::kReset);
  EXPECT_EQ(ParseControlCommand("reset").value(), ControlCommand::kReset);
  EXPECT_EQ(ParseControlCommand("engage\n").value(), ControlCommand::kEngage);
  EXPECT_EQ(ParseControlCommand(" park").value(), ControlCommand::kPark);
  for (const ControlCommand command :
       {ControlCommand::kEstopEngage, ControlCommand::kEstopRelease, ControlCommand::kEstopStatus,
        ControlCommand::kReset, ControlCommand::kHome, ControlCommand::kEngage,
        ControlCommand::kPark, ControlCommand::kStatus}) {
    EXPECT_EQ(ParseControlCommand(ToString(command)).value(), command);
  }
}

TEST(ParseControlCommand, AnythingElseIsAnErrorThatSaysWhatIsUnderstood) {
  for (const char* text : {"", "   ", "estop", "estop engage now", "engage now", "ENGAGE",
                           "estop park", "home please", "ESTOP ENGAGE", "reset please",
                           "estop\nengage\nrelease"}) {
    const auto parsed = ParseControlCommand(text);
    ASSERT_FALSE(parsed.has_value()) << text;
    EXPECT_NE(parsed.error().find("understood: home, engage, park, status, estop engage"),
              std::string::npos)
        << text;
  }
}

TEST(ControlReply, RoundTripsAndRejectsMalformedAnswers) {
  EXPECT_EQ(FormatControlReply(std::string{"done"}), "ok done");
  EXPECT_EQ(FormatControlReply(std::unexpected{std::string{"no"}}), "error no");
  EXPECT_EQ(ParseControlReply("ok done").value(), "done");
  EXPECT_EQ(ParseControlReply("error no").error(), "no");
  EXPECT_FALSE(ParseControlReply("maybe").has_value());
}

TEST(ControlServer, AnswersEachCommandWithTheHandlersWord) {
  const test::ScratchDir folder{"teleop_control"};
  const std::filesystem::path path = folder / "answers.sock";
  int engaged = 0;
  {
    ControlServer server{path, [&engaged](ControlCommand command)
                                   -> std::expected<std::string, std::string> {
                           if (command == ControlCommand::kEstopEngage) {
                             ++engaged;
                             return std::string{"engaged"};
                           }
                           return std::unexpected{std::string{"refused"}};
                         }};
    EXPECT_EQ((std::filesystem::status(path).permissions() & std::filesystem::perms::others_all),
              std::filesystem::perms::none);
    EXPECT_EQ(SendControlCommand(path, ControlCommand::kEstopEngage).value(), "engaged");
    EXPECT_EQ(SendControlCommand(path, ControlCommand::kReset).error(), "refused");
    EXPECT_EQ(server.answered(), 2U);
    EXPECT_EQ(engaged, 1);
    // A second drive on the same path is bad setup, and leaves the first one working.
    EXPECT_THROW((ControlServer{path, [](ControlCommand) {
                   return std::expected<std::string, std::string>{"x"};
                 }}),
                 SetupError);
    EXPECT_EQ(SendControlCommand(path, ControlCommand::kEstopEngage).value(), "engaged");
  }
  EXPECT_FALSE(std::filesystem::exists(path));  // unlinked at the end
}

TEST(ControlServer, NoDriveListeningIsAClearError) {
  const test::ScratchDir folder{"teleop_control"};
  const std::filesystem::path path = folder / "nobody.sock";
  const auto answer = SendControlCommand(path, ControlCommand::kEstopEngage);
  ASSERT_FALSE(answer.has_value());
  EXPECT_NE(answer.error().find("no teleop-master drive is running"), std::string::npos)
      << answer.error();
}

TEST(ControlServer, AStaleSocketFileIsReplaced) {
  const test::ScratchDir folder{"teleop_control"};
  const std::filesystem::path path = folder / "stale.sock";
  // A drive killed by SIGKILL leaves its bound file behind with no one receiving on it.
  UniqueFd stale{::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0)};
  ASSERT_TRUE(stale.valid());
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(stale.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address),
            0);
  stale.Reset();
  ASSERT_TRUE(std::filesystem::exists(path));
  const ControlServer server{path, [](ControlCommand) {
    return std::expected<std::string, std::string>{"fresh"};
  }};
  EXPECT_EQ(SendControlCommand(path, ControlCommand::kEstopStatus).value(), "fresh");
}

}  // namespace
}  // namespace teleop::master
