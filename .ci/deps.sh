#!/bin/sh
# Install what the build, the tests and validation need, from Debian only
# (with the argument `bench`: what the benchmarks need too; `fuzz`: clang
# with its libFuzzer and sanitizer runtimes, for make fuzz).
# As root: apt-get update once, then install what is missing.  Otherwise:
# print the exact command and stop.
set -e
need=""
if ! command -v povray >/dev/null 2>&1; then
  # installed but off PATH: apt-get cannot help, say so
  if command -v dpkg >/dev/null 2>&1 && dpkg -s povray >/dev/null 2>&1; then
    echo "deps: the povray package is installed, but no 'povray' command is on PATH ($PATH)" >&2
    exit 1
  fi
  need="$need povray"
fi
pkg-config --exists libpng 2>/dev/null || need="$need libpng-dev"
pkg-config --exists cmocka 2>/dev/null || need="$need libcmocka-dev"
command -v pkg-config >/dev/null 2>&1 || need="$need pkg-config"
# `deps.sh bench`: also libmuparser, the anchor of the expression benchmark.
if [ "${1:-}" = bench ]; then
  pkg-config --exists muparser 2>/dev/null || need="$need libmuparser-dev"
fi
# `deps.sh mutate`: the mutation driver is a Python script.
if [ "${1:-}" = mutate ]; then
  command -v python3 >/dev/null 2>&1 || need="$need python3"
fi
# `deps.sh fuzz`: clang; Debian's clang package brings libFuzzer's runtime.
if [ "${1:-}" = fuzz ]; then
  command -v clang >/dev/null 2>&1 || need="$need clang"
fi
[ -z "$need" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "deps: installing$need"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $need >/dev/null
else
  echo "deps: missing$need; run:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y$need" >&2
  exit 1
fi
