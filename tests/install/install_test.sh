#!/usr/bin/env bash
# ctest install.*: `cmake --install` of this build into a fresh prefix, then a project outside the
# tree configured with find_package(swarmnav CONFIG), built and run against it; and the installed
# executables run from the prefix (they find their QoS profiles relative to themselves).
# Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1; src=$2
work=$(mktemp -d /tmp/swarmnav-install-XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "install test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 || { tail -20 "$work/install.log"; fail "cmake --install failed"; }
for f in bin/swarmnav bin/swarmnav-sim bin/swarmnav-agent share/swarmnav/profiles/loopback.xml \
         share/swarmnav/profiles/lan.xml include/swarmnav/agent/formation.hpp include/swarmnav/core/messages.hpp \
         include/swarmnav/idl/swarmnav.h lib/cmake/swarmnav/swarmnavConfig.cmake; do
  [ -e "$prefix/$f" ] || fail "$f is not installed"
done

# The consumer project, against the installed tree only.
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  >"$work/consumer-configure.log" 2>&1 || { tail -30 "$work/consumer-configure.log"; fail "consumer: configure failed"; }
cmake --build "$work/consumer" -j 2 >"$work/consumer-build.log" 2>&1 || { tail -30 "$work/consumer-build.log"; fail "consumer: build failed"; }
out=$("$work/consumer/consumer")
echo "$out"
[ "$(echo "$out" | head -1)" = "formation 7 6" ] || fail "consumer: expected 'formation 7 6' (N = 7, M = 6, thesis 4.3.2), got '$(echo "$out" | head -1)'"
slots=$(echo "$out" | awk '$1 == "slot" {print $3}' | sort -n | tr '\n' ' ')
[ "$slots" = "0 1 2 3 4 5 " ] || fail "consumer: the 6 followers should take the 6 slots once each, got '$slots'"

# The installed executables, from the prefix.
"$prefix/bin/swarmnav" --version | grep -E '^swarmnav [0-9]+\.[0-9]+\.[0-9]+ \(' || fail "installed swarmnav --version"
"$prefix/bin/swarmnav" run --inproc --out "$work/run-inproc" --json >"$work/inproc.json" || fail "installed swarmnav run --inproc"
# Over DDS: the installed sim and agents are found next to swarmnav and the profiles beside them.
"$prefix/bin/swarmnav" run "$src/scenarios/outdoor_7.yaml" --out "$work/run-dds" --json >"$work/dds.json" 2>"$work/dds.err" \
  || { tail -20 "$work/dds.err"; for l in "$work"/run-dds/logs/*.log; do echo "== $l"; tail -5 "$l"; done; fail "installed swarmnav run over DDS"; }
grep -q "$prefix/share/swarmnav/profiles/loopback.xml" "$work"/run-dds/logs/sim.log \
  || fail "the installed sim did not load the installed profiles (logs/sim.log: $(grep -m1 -i profile "$work"/run-dds/logs/sim.log))"
echo "install test: passed"
