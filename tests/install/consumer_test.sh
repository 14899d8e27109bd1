#!/usr/bin/env bash
# cmake --install of a build tree into a fresh prefix, then a project outside
# dedstream finds the package there (find_package(dedstream)), links
# dedstream::dedstream and runs a small case; the installed binary prints the
# version of project().
#   consumer_test.sh BUILD_DIR VERSION
set -euo pipefail
build=$1 version=$2
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log"
for f in bin/dedstream include/dedstream/simulation.hpp include/dedstream/version.hpp lib/libdedstream.a \
         lib/cmake/dedstream/dedstreamConfig.cmake lib/cmake/dedstream/dedstreamConfigVersion.cmake \
         lib/cmake/dedstream/dedstreamTargets.cmake; do
    [ -e "$tmp/prefix/$f" ] || { echo "FAIL: cmake --install did not put $f in place"; cat "$tmp/install.log"; exit 1; }
done
# No header may point back into the source or build tree.
if grep -rl "$(cd "$here/../.." && pwd)" "$tmp/prefix/lib/cmake" >/dev/null; then
    echo "FAIL: the installed CMake package refers to the source tree"; exit 1; fi
out=$("$tmp/prefix/bin/dedstream" --version | head -n 1)  # line 2: the gas field formats of this build
[ "$out" = "dedstream $version" ] || { echo "FAIL: --version printed '$out', expected 'dedstream $version'"; exit 1; }
cmake -S "$here/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
    >"$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/consumer" -j2 >"$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
result=$("$tmp/consumer/consumer")
echo "$result"
grep -qE "^dedstream $version: 200 grains, [0-9]+ contacts, collided fraction at 13 mm: 0\.[0-9]+$" <<<"$result" ||
    { echo "FAIL: unexpected output of the consumer"; exit 1; }
# The version file refuses a major version the package is not.
cp -r "$here/consumer" "$tmp/src99"
sed -i 's/find_package(dedstream 0.1 REQUIRED)/find_package(dedstream 99 REQUIRED)/' "$tmp/src99/CMakeLists.txt"
if cmake -S "$tmp/src99" -B "$tmp/b99" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null 2>&1; then
    echo "FAIL: find_package(dedstream 99) accepted version $version"; exit 1; fi
echo "install_consumer: ok"
