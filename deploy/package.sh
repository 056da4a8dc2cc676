#!/usr/bin/env bash
# Builds the Debian packages teleop-common, teleop-master and teleop-slave (for /usr, with the
# configuration in /etc/teleop as conffiles) into build/package/, with the `package` preset.
#   deploy/package.sh            then, on a host: apt install ./teleop-common_*.deb ./teleop-master_*.deb
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
deploy/install-deps.sh
deploy/build.sh package
(cd build/package && cpack)
ls -l build/package/teleop-*.deb
