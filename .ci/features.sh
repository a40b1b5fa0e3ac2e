#!/usr/bin/env bash
# The off-by-default `mumps` feature (issue 15): install MUMPS 5.5 (MPI build), Open MPI
# and OpenBLAS from Debian, then lint and test the crates that have the feature, including
# the `mpirun -np 2` cases. Called by .ci/run; runs alone too (`bash .ci/features.sh`).
# The default build and `cargo test --workspace` never need any of this.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never
export CARGO_INCREMENTAL=0
step() { echo "== features: $1 ($(date -u +%T))"; }
step "apt packages"
pkgs=(libmumps-dev libopenmpi-dev openmpi-bin libopenblas0-pthread)
missing=()
for p in "${pkgs[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Open MPI refuses root without these (CI containers run as root), and containers often
# forbid the cross-memory attach of its shared-memory transport
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
step "clippy --features mumps"
cargo clippy --locked -p railnoise-fem -p railnoise-helmholtz -p railnoise-coupling -p railnoise \
  --features railnoise/mumps --all-targets -- -D warnings
step "tests --features mumps (MUMPS vs faer, out-of-core, mpirun -np 2)"
cargo test --locked -p railnoise-fem --features mumps --test mumps
cargo test --locked -p railnoise-helmholtz --features mumps --test mumps
cargo test --locked -p railnoise --features mumps --test mumps_band
step "example mumps_ranks on 2 ranks"
cargo build --locked -p railnoise-fem --features mumps --example mumps_ranks
TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
mpirun --oversubscribe -np 2 "$TARGET/debug/examples/mumps_ranks" 4
step "features done"
