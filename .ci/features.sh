#!/usr/bin/env bash
# The off-by-default `mumps` and `mpi` features (issue 15): install MUMPS 5.5 (MPI build),
# Open MPI, OpenBLAS and libclang (rsmpi's bindgen) from Debian, then lint and test what the
# features add, including the `mpirun -np 2` cases. Called by .ci/run; runs alone too
# (`bash .ci/features.sh`). The default build and `cargo test --workspace` never need any of this.
#
# Lean on purpose (CI budget): every cargo call has ONE shape, the three crates with code under
# the features and both features on, so faer/rayon/the workspace crates are compiled once for
# the tests (one dev build) and once for clippy (one check build), never per crate.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never
export CARGO_INCREMENTAL=0
TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
step() { echo "== features: $1 ($(date -u +%T))"; }
step "apt packages"
pkgs=(libmumps-dev libopenmpi-dev openmpi-bin libopenblas0-pthread libclang-dev)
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
# The tests skip their `mpirun` cases with a note when mpirun is missing; here it must be there
command -v mpirun >/dev/null || { echo "features: mpirun not found after the install" >&2; exit 1; }
# Open MPI refuses root without these (CI containers run as root), and containers often
# forbid the cross-memory attach of its shared-memory transport
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none
# The one shape: the crates whose code has `cfg(feature = "mumps"|"mpi")`, both features on
# (railnoise's features switch fem's and helmholtz's on too: one feature resolution)
shape=(--locked -p railnoise-fem -p railnoise-helmholtz -p railnoise --features railnoise/mumps,railnoise/mpi)
step "tests --features mumps,mpi: MUMPS vs faer (in RAM, out-of-core, mpirun -np 2), the band's acoustic system"
cargo test "${shape[@]}" --test mumps --test mumps_band
step "tests --features mpi: mpirun -np 2 railnoise run equals an unsharded run"
cargo test "${shape[@]}" --test shards -- mpirun
step "example mumps_ranks on 2 ranks"
cargo build "${shape[@]}" --example mumps_ranks
mpirun --oversubscribe -np 2 "$TARGET/debug/examples/mumps_ranks" 4
step "clippy --features mumps,mpi (the code the features add: lib, bin, tests, examples)"
cargo clippy "${shape[@]}" --lib --bins --tests --examples -- -D warnings
step "features done"
