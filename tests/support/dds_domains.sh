# DDS domains for shell tests, reserved at run time (source this file). The same allocator as
# dds_domain.hpp: an exclusive flock on ${TMPDIR:-/tmp}/teleop-dds-domains/ID.lock, held by a
# descriptor of this shell that every process the script starts inherits, so the domain stays
# taken until the script and all of its children have ended. The pool is dds_domain.cpp's:
# 1..232 without 42 (the deployed default) and 184 (the soak's default).
#
#   source "$(dirname "$0")/../support/dds_domains.sh"
#   teleop_reserve_dds_domain domain          # sets $domain, or fails with a message
#
# TELEOP_TEST_DOMAIN_POOL (ids, space-separated) and TELEOP_TEST_DOMAIN_DIR replace the pool
# and the lock folder, for the allocator's own test.

# The ids tried, in order.
teleop_dds_domain_pool() {
  if [[ -n ${TELEOP_TEST_DOMAIN_POOL:-} ]]; then
    echo "$TELEOP_TEST_DOMAIN_POOL"
    return
  fi
  local id ids=()
  for ((id = 1; id <= 232; id++)); do
    [[ $id == 42 || $id == 184 ]] || ids+=("$id")
  done
  echo "${ids[*]}"
}

# teleop_reserve_dds_domain VAR: reserves the first free id of the pool and stores it in VAR.
# (Its locals carry a prefix so that VAR may be any name the caller likes.)
teleop_reserve_dds_domain() {
  local -n teleop_reserved_=$1
  local teleop_dir_=${TELEOP_TEST_DOMAIN_DIR:-${TMPDIR:-/tmp}/teleop-dds-domains}
  local teleop_id_ teleop_fd_ teleop_pool_
  mkdir -p "$teleop_dir_" || { echo "cannot make the DDS domain lock folder $teleop_dir_" >&2; return 1; }
  chmod 1777 "$teleop_dir_" 2>/dev/null || true
  teleop_pool_=$(teleop_dds_domain_pool)
  for teleop_id_ in $teleop_pool_; do
    [[ -e $teleop_dir_/$teleop_id_.lock ]] || : 2>/dev/null >> "$teleop_dir_/$teleop_id_.lock"
    # (No redirection of stderr on this exec: it would stay on the shell.)
    [[ -r $teleop_dir_/$teleop_id_.lock ]] || continue
    exec {teleop_fd_}< "$teleop_dir_/$teleop_id_.lock" || continue
    if flock -n "$teleop_fd_"; then
      teleop_reserved_=$teleop_id_
      return 0
    fi
    exec {teleop_fd_}<&-
  done
  echo "no free DDS domain: all $(wc -w <<< "$teleop_pool_") ids of the test pool are reserved" \
       "(lock files in $teleop_dir_)" >&2
  return 1
}
