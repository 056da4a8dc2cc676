#include "dds_domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace teleop::test {

namespace {

// The last id of Fast DDS's default port mapping (7400 + 250 x domain stays below 65536).
constexpr std::uint32_t kLastDomainId = 232;

// Ids the deployed configurations and demos use when given none (participant.hpp's default,
// deploy/systemd/*.env, deploy/demo.sh) and the soak's default (deploy/soak.sh).
constexpr std::uint32_t kDeployedDomainIds[] = {42, 184};

}  // namespace

DdsDomainPool DefaultDdsDomainPool() {
  const char* tmpdir = std::getenv("TMPDIR");
  DdsDomainPool pool;
  pool.lock_dir = std::filesystem::path{tmpdir != nullptr && *tmpdir != '\0' ? tmpdir : "/tmp"} /
                  "teleop-dds-domains";
  for (std::uint32_t id = 1; id <= kLastDomainId; ++id) {
    bool deployed = false;
    for (const std::uint32_t taken : kDeployedDomainIds) deployed = deployed || id == taken;
    if (!deployed) pool.ids.push_back(id);
  }
  return pool;
}

DdsDomain::DdsDomain() : DdsDomain{DefaultDdsDomainPool()} {}

DdsDomain::DdsDomain(const DdsDomainPool& pool) {
  std::error_code error;
  std::filesystem::create_directories(pool.lock_dir, error);
  if (error) {
    throw std::runtime_error{"cannot make the DDS domain lock folder " + pool.lock_dir.string() +
                             ": " + error.message()};
  }
  // Other users' tests share the folder, as they share /tmp.
  ::chmod(pool.lock_dir.c_str(), 01777);
  for (const std::uint32_t id : pool.ids) {
    const std::filesystem::path file = pool.lock_dir / (std::to_string(id) + ".lock");
    // Read-only is enough for flock and works on another user's lock file. No O_CLOEXEC: the
    // children inherit the descriptor and with it the reservation.
    const int fd = ::open(file.c_str(), O_RDONLY | O_CREAT, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw std::runtime_error{"no free DDS domain: all " + std::to_string(pool.ids.size()) +
                           " ids of the test pool are reserved (lock files in " +
                           pool.lock_dir.string() + ")"};
}

DdsDomain::~DdsDomain() {
  if (fd_ >= 0) ::close(fd_);
}

DdsDomain::DdsDomain(DdsDomain&& other) noexcept
    : id_{other.id_}, fd_{std::exchange(other.fd_, -1)} {}

DdsDomain& DdsDomain::operator=(DdsDomain&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    id_ = other.id_;
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

}  // namespace teleop::test
