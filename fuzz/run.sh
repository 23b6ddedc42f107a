#!/usr/bin/env bash
# The fuzz targets, built and run without cargo-fuzz (plain cargo on a stable toolchain):
#   fuzz/run.sh list                          the targets (the [[bin]] names in fuzz/Cargo.toml)
#   fuzz/run.sh build                         build every target in one `cargo build`
#   fuzz/run.sh bin-dir                       the folder the built targets are in
#   fuzz/run.sh TARGET SECONDS [libFuzzer flags]
#                                             build, then fuzz TARGET for SECONDS, its corpus
#                                             seeded from the files the project ships
# The build is what `cargo fuzz build --sanitizer none` does: a release build for the host
# triple (so the flags below reach neither build scripts nor proc macros) with libFuzzer's
# coverage instrumentation, `cfg(fuzzing)`, debug assertions and overflow checks. No sanitizer
# runtime is needed; a panic is still a crash. A crashing input is written to
# fuzz/artifacts/TARGET/ and the run exits non-zero.
# cargo-fuzz also builds with one codegen unit (faster fuzzing, a slower build); for a long run:
#   CARGO_PROFILE_RELEASE_CODEGEN_UNITS=1 fuzz/run.sh TARGET SECONDS
# (`cargo fuzz run --sanitizer none TARGET` works too, with RUSTC_BOOTSTRAP=1 on stable.)
# The build goes to fuzz/target/, or with CARGO_TARGET_DIR set to its folder `fuzz/` (a
# relative CARGO_TARGET_DIR is taken from the folder run.sh is called in, as cargo would):
# the instrumented build never shares a folder, nor its lock, with the crate's own builds.
set -euo pipefail
usage="usage: fuzz/run.sh list | build | bin-dir | TARGET SECONDS [libFuzzer flags]"
if [ -n "${CARGO_TARGET_DIR:-}" ]; then
  case $CARGO_TARGET_DIR in
    /*) ;;
    *) CARGO_TARGET_DIR=$PWD/$CARGO_TARGET_DIR ;;
  esac
  export CARGO_TARGET_DIR=${CARGO_TARGET_DIR%/}/fuzz
fi
cd "$(dirname "$0")"

targets() { # the [[bin]] names of fuzz/Cargo.toml, one a line
  awk '/^\[\[bin\]\]/ { bin = 1; next }
       /^\[/ { bin = 0 }
       bin && $1 == "name" { gsub(/"/, "", $3); print $3 }' Cargo.toml
}

triple=$(rustc -vV | sed -n 's/^host: //p')
bin_dir() { # where cargo puts the targets: its target folder (as it resolves it), triple, release
  local dir
  dir=$(cargo metadata --no-deps --format-version 1 |
    sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')
  [ -n "$dir" ] || { echo "run.sh: cargo metadata gave no target_directory" >&2; exit 1; }
  echo "$dir/$triple/release"
}
build() {
  local flags=(
    --cfg fuzzing
    -Cpasses=sancov-module
    -Cllvm-args=-sanitizer-coverage-level=4
    -Cllvm-args=-sanitizer-coverage-inline-8bit-counters
    -Cllvm-args=-sanitizer-coverage-pc-table
    -Cllvm-args=-sanitizer-coverage-trace-compares
    -Cllvm-args=-sanitizer-coverage-stack-depth
    -Cllvm-args=-simplifycfg-branch-fold-threshold=0
    -Clink-dead-code
    -Cdebug-assertions
    -Coverflow-checks
  )
  RUSTFLAGS="${flags[*]} ${RUSTFLAGS:-}" cargo build --release --target "$triple" --bins
}

case ${1:-} in
  list) targets; exit 0 ;;
  build) build; exit 0 ;;
  bin-dir) bin_dir; exit 0 ;;
  "" | -*) echo "$usage" >&2; exit 2 ;;
esac
[ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }
target=$1
seconds=$2
shift 2
if ! targets | grep -qx -- "$target"; then
  echo "run.sh: no fuzz target $target (targets: $(targets | tr '\n' ' '))" >&2
  exit 2
fi
build
bin=$(bin_dir)/$target
corpus=corpus/$target
mkdir -p "$corpus" "artifacts/$target"
seed() { # copy shipped files matching the globs into the corpus (names by content hash)
  for f in "$@"; do
    [ -f "$f" ] || continue
    cp "$f" "$corpus/seed-$(sha1sum "$f" | cut -c1-16)"
  done
}
case $target in
  mission) seed ../missions/*.toml ;;
  divelog) seed ../assets/logs/*.csv ;;
  fit_tables) seed ../tests/data/*.csv ;;
  ctd) seed ../tests/data/ctd/*.cnv ;;
  stations) seed ../assets/cruise/*.csv ;;
  usbl) # the recorded feed, in pieces of 50 lines (a whole feed is longer than -max_len)
    for f in ../assets/live/*; do split -l 50 "$f" "$corpus/seed-$(basename "$f")-"; done ;;
  survey) # the survey files whole, the ship's GGA recording in pieces of 200 lines
    seed ../assets/locate/*.txt ../assets/locate/*.log
    for f in ../assets/locate/*.nmea; do split -l 200 "$f" "$corpus/seed-$(basename "$f")-"; done ;;
  *) echo "run.sh: no seeds known for target $target" >&2 ;;
esac
# Inputs that once crashed a target stay in its corpus.
seed regressions/"$target"/*
exec "$bin" -artifact_prefix="artifacts/$target/" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 "$@" "$corpus"
