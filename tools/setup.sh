#!/usr/bin/env bash
# Install every Debian package btwsim needs (idempotent, non-interactive).
# Run as root on Debian 12.  Prints nothing new when all are present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  clang                        # the UBSan build of tools/test.sh --sanitize
  libclang-rt-dev              # libFuzzer and clang's sanitizer runtimes (tools/fuzz.sh; only Recommended by clang)
  sumo                         # libsumo, libtraci, netconvert, sumo-gui
  libopenblas-dev liblapacke-dev libsuitesparse-dev libarpack2-dev
  libxml2-dev libxml2-utils libfftw3-dev libgsl-dev libcmocka-dev
  python3-matplotlib python3-numpy
  python3-scipy                # tools/bench/comfort_numpy.py (the comfort benchmark)
  xvfb xauth                   # a virtual display for the sumo-gui test
  libopenmpi-dev openmpi-bin   # btwsim sweep on MPI (mpirun -np N btwsim sweep ...)
  chromium                     # tests/cli/report_browser.sh: the report in a real browser (headless)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
