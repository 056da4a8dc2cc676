#pragma once
// DDS domains for tests, reserved at run time so that tests running side by side (CTest's
// parallel cases, other checkouts on the same machine) never share one. A reservation is an
// exclusive flock on the domain's lock file; the descriptor is inherited by the processes the
// test starts, so the domain stays taken until the test and all of its children have ended.
// dds_domains.sh is the same allocator for shell tests: both use the same lock files and pool.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace teleop::test {

/// Where the lock files are and which domain ids may be handed out, in the order tried.
struct DdsDomainPool {
  std::filesystem::path lock_dir;
  std::vector<std::uint32_t> ids;
};

/// The pool every test uses: ids 1..232 (Fast DDS's default port mapping ends at 232) without
/// the ids the deployed configurations and the demos use by default (42, the soak's 184);
/// lock files under `${TMPDIR:-/tmp}/teleop-dds-domains/`.
[[nodiscard]] DdsDomainPool DefaultDdsDomainPool();

/// One reserved domain, released when the last holder of its descriptor ends. Move-only.
class DdsDomain {
 public:
  /// Reserves the first free id of the default pool; throws std::runtime_error when all are
  /// taken or the lock folder cannot be made.
  DdsDomain();
  explicit DdsDomain(const DdsDomainPool& pool);
  ~DdsDomain();
  DdsDomain(DdsDomain&& other) noexcept;
  DdsDomain& operator=(DdsDomain&& other) noexcept;
  DdsDomain(const DdsDomain&) = delete;
  DdsDomain& operator=(const DdsDomain&) = delete;

  [[nodiscard]] std::uint32_t Id() const noexcept { return id_; }
  /// The id in decimal, for a command line's `--domain`.
  [[nodiscard]] std::string Arg() const { return std::to_string(id_); }

 private:
  std::uint32_t id_ = 0;
  int fd_ = -1;
};

}  // namespace teleop::test
