#include "teleop/master/control_channel.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

#include "teleop/core/setup_error.hpp"
#include "teleop/core/unique_fd.hpp"

namespace teleop::master {
namespace {

constexpr std::size_t kMaxDatagram = 512;

std::vector<std::string_view> Words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' ||
                               text[i] == '\r')) {
      ++i;
    }
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\n' &&
           text[i] != '\r') {
      ++i;
    }
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  return words;
}

std::string SystemError(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

// The address of `path`, or an error when it does not fit sun_path.
std::expected<sockaddr_un, std::string> AddressOf(const std::filesystem::path& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string text = path.string();
  if (text.empty() || text.size() >= sizeof address.sun_path) {
    return std::unexpected{"control socket path \"" + text + "\" is empty or longer than " +
                           std::to_string(sizeof address.sun_path - 1) + " characters"};
  }
  std::memcpy(address.sun_path, text.c_str(), text.size() + 1);
  return address;
}

// A datagram socket of the local domain, closed by its owner.
UniqueFd OpenSocket() noexcept {
  return UniqueFd{::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0)};
}

// Whether some process receives on the socket at `address` (a stale file refuses).
bool SomeoneListens(const sockaddr_un& address) {
  const UniqueFd probe = OpenSocket();
  return probe.get() >= 0 &&
         ::connect(probe.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
}

}  // namespace

const char* ToString(ControlCommand command) noexcept {
  switch (command) {
    case ControlCommand::kEstopEngage: return "estop engage";
    case ControlCommand::kEstopRelease: return "estop release";
    case ControlCommand::kEstopStatus: return "estop status";
    case ControlCommand::kReset: return "reset";
    case ControlCommand::kHome: return "home";
    case ControlCommand::kEngage: return "engage";
    case ControlCommand::kPark: return "park";
    case ControlCommand::kStatus: return "status";
  }
  return "unknown";
}

std::expected<ControlCommand, std::string> ParseControlCommand(std::string_view text) {
  const std::vector<std::string_view> words = Words(text);
  const std::string understood =
      "understood: home, engage, park, status, estop engage, estop release, estop status, "
      "estop reset, reset";
  if (words.empty()) return std::unexpected{"empty command; " + understood};
  if (words.size() == 1) {
    if (words[0] == "reset") return ControlCommand::kReset;
    if (words[0] == "home") return ControlCommand::kHome;
    if (words[0] == "engage") return ControlCommand::kEngage;
    if (words[0] == "park") return ControlCommand::kPark;
    if (words[0] == "status") return ControlCommand::kStatus;
  }
  if (words.size() == 2 && words[0] == "estop") {
    if (words[1] == "engage") return ControlCommand::kEstopEngage;
    if (words[1] == "release") return ControlCommand::kEstopRelease;
    if (words[1] == "status") return ControlCommand::kEstopStatus;
    if (words[1] == "reset") return ControlCommand::kReset;
  }
  return std::unexpected{"unknown command \"" + std::string{text.substr(0, 64)} + "\"; " +
                         understood};
}

std::string FormatControlReply(const std::expected<std::string, std::string>& result) {
  return result ? "ok " + *result : "error " + result.error();
}

std::expected<std::string, std::string> ParseControlReply(std::string_view text) {
  if (text.starts_with("ok ")) return std::string{text.substr(3)};
  if (text == "ok") return std::string{};
  if (text.starts_with("error ")) return std::unexpected{std::string{text.substr(6)}};
  return std::unexpected{"malformed answer from the drive: \"" +
                         std::string{text.substr(0, 64)} + "\""};
}

std::filesystem::path DefaultControlSocketPath() {
  const char* runtime = std::getenv("XDG_RUNTIME_DIR");
  const std::filesystem::path folder = runtime != nullptr && runtime[0] != '\0'
                                           ? std::filesystem::path{runtime} / "teleop"
                                           : std::filesystem::path{"/run/teleop"};
  return folder / "master.sock";
}

ControlServer::ControlServer(std::filesystem::path path, Handler handle)
    : path_{std::move(path)}, handle_{std::move(handle)} {
  const auto address = AddressOf(path_);
  if (!address) throw SetupError(address.error() + " (--control-socket)");
  std::error_code error;
  if (path_.has_parent_path() && !std::filesystem::exists(path_.parent_path(), error)) {
    std::filesystem::create_directories(path_.parent_path(), error);
    if (error) {
      throw SetupError("cannot create the control socket's folder " +
                       path_.parent_path().string() + ": " + error.message() +
                       " (--control-socket)");
    }
    ::chmod(path_.parent_path().c_str(), 0770);
  }
  UniqueFd socket = OpenSocket();
  if (socket.get() < 0) throw SetupError(SystemError("control socket"));
  // 0660: the user and group of the drive may send; the credentials are checked as well.
  const mode_t old_mask = ::umask(0117);
  int bound = ::bind(socket.get(), reinterpret_cast<const sockaddr*>(&*address), sizeof *address);
  if (bound != 0 && errno == EADDRINUSE) {
    if (SomeoneListens(*address)) {
      ::umask(old_mask);
      throw SetupError("another teleop-master drive listens on the control socket " +
                       path_.string() + " (give each drive its own --control-socket)");
    }
    ::unlink(path_.c_str());  // a stale file left by a drive that was killed
    bound = ::bind(socket.get(), reinterpret_cast<const sockaddr*>(&*address), sizeof *address);
  }
  ::umask(old_mask);
  if (bound != 0) {
    throw SetupError(SystemError("cannot bind the control socket " + path_.string()) +
                     " (--control-socket)");
  }
  const int on = 1;
  ::setsockopt(socket.get(), SOL_SOCKET, SO_PASSCRED, &on, sizeof on);
  fd_ = std::move(socket);
  thread_ = std::thread{[this] { Run(); }};
}

ControlServer::~ControlServer() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  ::unlink(path_.c_str());
}

void ControlServer::Run() {
  std::array<char, kMaxDatagram> buffer{};
  alignas(cmsghdr) std::array<char, CMSG_SPACE(sizeof(ucred))> control{};
  while (!stop_.load()) {
    pollfd wait{fd_.get(), POLLIN, 0};
    // Bounded, so that the destructor's stop is seen within 100 ms.
    if (::poll(&wait, 1, 100) <= 0) continue;
    sockaddr_un sender{};
    iovec data{buffer.data(), buffer.size()};
    msghdr message{};
    message.msg_name = &sender;
    message.msg_namelen = sizeof sender;
    message.msg_iov = &data;
    message.msg_iovlen = 1;
    message.msg_control = control.data();
    message.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_.get(), &message, MSG_DONTWAIT);
    if (n < 0) continue;
    bool allowed = false;
    for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_CREDENTIALS) {
        ucred credentials{};
        std::memcpy(&credentials, CMSG_DATA(c), sizeof credentials);
        allowed = credentials.uid == ::getuid() || credentials.gid == ::getgid() ||
                  credentials.uid == 0;
      }
    }
    std::expected<std::string, std::string> result;
    if (!allowed) {
      refused_.fetch_add(1);
      result = std::unexpected{std::string{"permission denied: not this drive's user or group"}};
    } else {
      const auto command =
          ParseControlCommand(std::string_view{buffer.data(), static_cast<std::size_t>(n)});
      result = command ? handle_(*command) : std::unexpected{command.error()};
      answered_.fetch_add(1);
    }
    if (message.msg_namelen > sizeof(sa_family_t)) {
      const std::string reply = FormatControlReply(result);
      ::sendto(fd_.get(), reply.data(), reply.size(), MSG_DONTWAIT,
               reinterpret_cast<const sockaddr*>(&sender), message.msg_namelen);
    }
  }
}

std::expected<std::string, std::string> SendControlCommand(const std::filesystem::path& path,
                                                           ControlCommand command,
                                                           std::chrono::milliseconds timeout) {
  const auto address = AddressOf(path);
  if (!address) return std::unexpected{address.error()};
  const UniqueFd socket = OpenSocket();
  if (socket.get() < 0) return std::unexpected{SystemError("socket")};
  // An abstract address of the kernel's choosing, for the answer to come back to.
  sockaddr_un self{};
  self.sun_family = AF_UNIX;
  if (::bind(socket.get(), reinterpret_cast<const sockaddr*>(&self), sizeof(sa_family_t)) != 0) {
    return std::unexpected{SystemError("bind")};
  }
  const std::string text = ToString(command);
  if (::sendto(socket.get(), text.data(), text.size(), 0,
               reinterpret_cast<const sockaddr*>(&*address), sizeof *address) < 0) {
    if (errno == ENOENT || errno == ECONNREFUSED) {
      return std::unexpected{"no teleop-master drive is running with the control socket " +
                             path.string() + " (" + std::strerror(errno) + ")"};
    }
    return std::unexpected{SystemError("cannot send to the control socket " + path.string())};
  }
  pollfd wait{socket.get(), POLLIN, 0};
  const int ready = ::poll(&wait, 1, static_cast<int>(timeout.count()));
  if (ready <= 0) {
    return std::unexpected{"no answer from the drive at " + path.string() + " within " +
                           std::to_string(timeout.count()) + " ms"};
  }
  std::array<char, kMaxDatagram> buffer{};
  const ssize_t n = ::recv(socket.get(), buffer.data(), buffer.size(), 0);
  if (n < 0) return std::unexpected{SystemError("receive")};
  return ParseControlReply(std::string_view{buffer.data(), static_cast<std::size_t>(n)});
}

}  // namespace teleop::master
