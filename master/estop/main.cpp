// teleop-estop: an independent emergency-stop station. Its own process and DDS participant on
// any host of the domain; its word on teleop/emergency_stop (station NAME, keyed by the
// vehicle id) is written on every change and every 0.5 s. The vehicle stays stopped while
// any station's stop is engaged, and after the last release it needs the commander's reset.
//
// Commands on stdin, one per line (a person at its terminal, or a script): engage (e),
// release (r), status (s); and optionally mapped evdev buttons (--engage-button,
// --release-button: PATH:CODE). A mapped device that is missing or lost engages the stop and
// refuses every release until it is back (fail-safe). It starts engaged unless told
// --start-released: a station that comes up must not release a stop by itself. SIGINT or SIGTERM end it; its last word stays
// with the vehicle (transient local), so a station that ends engaged leaves the vehicle
// stopped until it is restarted and released.
//
// Exit status: 0 ended by a signal (or `quit`); 2 bad setup (options, DDS profiles); CLI11's
// codes (100 and up) for a bad command line.

#include <poll.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "teleop/master/estop_publisher.hpp"
#include "station_button.hpp"
#include "teleop/core/run_until.hpp"
#include "teleop/core/setup_error.hpp"
#include "teleop/dds/cli_options.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/core/version.hpp"

namespace {


std::string DefaultStation() {
  std::array<char, 64> host{};
  if (::gethostname(host.data(), host.size() - 1) != 0) return "estop";
  return ("estop@" + std::string{host.data()}).substr(0, 32);
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r' ||
                           text.back() == '\n')) {
    text.remove_suffix(1);
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"teleop-estop: an emergency-stop station of its own. Commands on stdin, one per "
               "line: engage (e), release (r), status (s), quit (q)"};
  app.set_version_flag("--version", teleop::VersionLine("teleop-estop"));
  teleop::dds::CliOptions dds_options;
  teleop::dds::AddCliOptions(app, dds_options, "estop");
  std::string station = DefaultStation();
  std::uint32_t vehicle_id = 1;
  bool start_released = false;
  app.add_option("--station", station,
                 "this station's name on the topic (1..32 characters; not \"master\"); "
                 "default estop@HOSTNAME")
      ->capture_default_str();
  app.add_option("--vehicle-id", vehicle_id, "the vehicle this station stops")
      ->capture_default_str();
  app.add_flag("--start-released", start_released,
               "start released (default: engaged, so that a station coming up never releases "
               "a stop by itself)");
  std::string engage_button;
  std::string release_button;
  app.add_option("--engage-button", engage_button,
                 "an evdev button that engages: PATH:CODE (KEY_*/BTN_* code, see evtest)");
  app.add_option("--release-button", release_button,
                 "an evdev button that releases: PATH:CODE (may be the same device)");
  app.footer("Exit status: 0 ended by SIGINT/SIGTERM or quit; 2 bad setup; 100 and up a bad "
             "command line.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }
  // Before the participant comes up (and starts its threads): a signal during its start
  // still ends the station with its last word published, not by the default action.
  const teleop::TerminationSignalWatch signals;
  const std::atomic<bool>& stop = signals.stop_requested();

  try {
    if (station.empty() || station.size() > 32) {
      throw teleop::SetupError("--station must have 1 to 32 characters");
    }
    if (station == "master") {
      throw teleop::SetupError("--station master is the master's own stop: choose another");
    }
    using teleop::master::estop::ButtonSpec;
    using teleop::master::estop::ParseButtonSpec;
    using teleop::master::estop::StationButton;
    std::optional<ButtonSpec> engage_spec;
    std::optional<ButtonSpec> release_spec;
    for (const auto& [text, spec, option] :
         {std::tuple{&engage_button, &engage_spec, "--engage-button"},
          std::tuple{&release_button, &release_spec, "--release-button"}}) {
      if (text->empty()) continue;
      const auto parsed = ParseButtonSpec(*text);
      if (!parsed) throw teleop::SetupError(std::string{option} + ": " + parsed.error());
      *spec = *parsed;
    }
    // One reader per node: both buttons on one device share it.
    std::vector<std::unique_ptr<StationButton>> inputs;
    const auto code = [](const std::optional<ButtonSpec>& spec) {
      return spec ? std::optional{spec->code} : std::nullopt;
    };
    if (engage_spec && release_spec && engage_spec->path == release_spec->path) {
      inputs.push_back(std::make_unique<StationButton>(engage_spec->path, code(engage_spec),
                                                       code(release_spec)));
    } else {
      if (engage_spec) {
        inputs.push_back(
            std::make_unique<StationButton>(engage_spec->path, code(engage_spec), std::nullopt));
      }
      if (release_spec) {
        inputs.push_back(
            std::make_unique<StationButton>(release_spec->path, std::nullopt, code(release_spec)));
      }
    }
    const teleop::dds::ParticipantOptions participant_options =
        teleop::dds::ToParticipantOptions(dds_options, "teleop-estop " + station, "estop");
    teleop::dds::Participant participant{participant_options};

    bool engaged = !start_released;
    const std::string reason_engaged = "engaged at station " + station;
    const std::string reason_released = "released at station " + station;
    teleop::master::EstopPublisher publisher{participant, vehicle_id, station, engaged,
                                             engaged ? reason_engaged : reason_released};
    const std::string who = "teleop-estop: station " + station + ", vehicle " +
                            std::to_string(vehicle_id) + ", domain " +
                            std::to_string(dds_options.domain_id) + ": ";
    const auto say = [&](std::string_view what) { std::cout << who << what << std::endl; };
    say(engaged ? "ENGAGED" : "released");

    const auto engage = [&](std::string_view why) {
      if (!engaged) {
        engaged = true;
        publisher.Set(true, reason_engaged);
      }
      say(std::string{"ENGAGED"} + std::string{why});
    };
    // A release, unless a mapped button's device is lost: the station could not stop then.
    const auto release = [&](std::string_view why) {
      for (const auto& input : inputs) {
        if (!input->open()) {
          say("release refused: the button device " + input->path().string() +
              " is lost (the stop stays engaged until it is back)");
          return;
        }
      }
      if (engaged) {
        engaged = false;
        publisher.Set(false, reason_released);
      }
      say(std::string{"released"} + std::string{why} +
          " (the vehicle stays stopped until its commander's reset)");
    };
    const auto poll_buttons = [&] {
      const double now_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
              .count();
      for (const auto& input : inputs) {
        const auto events = input->Poll(now_s);
        if (events.lost_now) {
          engage(" (the button device " + input->path().string() + " is lost)");
        }
        if (events.back_now) say("the button device " + input->path().string() + " is back");
        // Engage wins when both were pressed within one poll.
        if (events.engage_pressed) {
          engage(" (button)");
        } else if (events.release_pressed) {
          release(" (button)");
        }
      }
    };
    poll_buttons();

    bool stdin_open = true;
    std::string pending;
    std::array<char, 256> buffer{};
    bool quit = false;
    while (!stop.load() && !quit) {
      std::vector<pollfd> waits;
      if (stdin_open) waits.push_back({STDIN_FILENO, POLLIN, 0});
      for (const auto& input : inputs) {
        if (input->open()) waits.push_back({input->fd(), POLLIN, 0});
      }
      // Bounded, so that a signal is seen and a lost button reopened within 100 ms.
      const int ready = ::poll(waits.data(), waits.size(), 100);
      poll_buttons();
      if (ready <= 0 || !stdin_open || (waits[0].revents & (POLLIN | POLLHUP)) == 0) continue;
      const ssize_t n = ::read(STDIN_FILENO, buffer.data(), buffer.size());
      if (n <= 0) {
        // End of input (a service without a terminal, a script that is done): the station
        // keeps its word and runs on until a signal.
        stdin_open = false;
        continue;
      }
      pending.append(buffer.data(), static_cast<std::size_t>(n));
      std::size_t end = 0;
      while ((end = pending.find('\n')) != std::string::npos) {
        const std::string line{Trim(std::string_view{pending}.substr(0, end))};
        pending.erase(0, end + 1);
        if (line.empty()) continue;
        if (line == "engage" || line == "e") {
          engage("");
        } else if (line == "release" || line == "r") {
          release("");
        } else if (line == "status" || line == "s") {
          say(std::string{engaged ? "ENGAGED" : "released"} + "; " +
              std::to_string(publisher.MatchedReaders()) + " reader(s) matched, " +
              std::to_string(publisher.written()) + " samples written");
        } else if (line == "quit" || line == "q") {
          quit = true;
          break;
        } else {
          std::cerr << "teleop-estop: unknown command \"" << line
                    << "\": engage (e), release (r), status (s), quit (q)" << std::endl;
        }
      }
    }
    say(std::string{"ending; the vehicle keeps this station's last word: "} +
        (engaged ? "ENGAGED" : "released"));
  } catch (const teleop::SetupError& error) {
    return teleop::ReportSetupError("teleop-estop", error);
  } catch (const std::exception& error) {
    std::cerr << "teleop-estop: error: " << error.what() << '\n';
    return 1;
  }
  return 0;
}
