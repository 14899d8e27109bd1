#!/usr/bin/env bash
# What the shared libraries dedstream links cost at start-up, apart from dedstream itself (docs/performance.md,
# "Start-up and small runs"): an empty C++ program linked against none, all, and all but one of them, against
# /bin/true and `dedstream --version`; `perf stat -r RUNS` of each (elapsed time, mean and spread). A benchmark, not
# a test: it prints figures and judges nothing.
# Usage: bench/library_startup.sh BUILD/dedstream [RUNS=200]
set -eu
bin=$1 runs=${2:-200}
command -v perf >/dev/null || { echo "bench/library_startup: needs perf (linux-perf)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo '#include <cstdio>
int main() { std::puts("x"); }' >"$tmp/m.cpp"
libs=(-lfmt -ltomlplusplus -lz -lnlopt -lgomp)  # what dedstream linked before it linked its runtime statically
g++ -O2 "$tmp/m.cpp" -o "$tmp/none"
# libstdc++ itself: a program that uses it (a std::string), linked against the shared and the static library
# (what DEDSTREAM_STATIC_RUNTIME chooses for build/dedstream).
echo '#include <cstdio>
#include <string>
int main(int argc, char**) { std::string s(argc + 30, 120); std::puts(s.c_str()); }' >"$tmp/s.cpp"
g++ -O2 "$tmp/s.cpp" -o "$tmp/stdcxx_shared"
g++ -O2 "$tmp/s.cpp" -o "$tmp/stdcxx_static" -static-libstdc++
g++ -O2 "$tmp/m.cpp" -o "$tmp/all" -Wl,--no-as-needed "${libs[@]}"
for drop in "${libs[@]}"; do
    g++ -O2 "$tmp/m.cpp" -o "$tmp/without${drop#-l}" -Wl,--no-as-needed $(printf '%s\n' "${libs[@]}" | grep -vx -- "$drop")
done
time_of() { perf stat -r "$runs" "$@" 2>&1 >/dev/null | awk '/elapsed/ {printf "%.3f ms +- %.3f\n", $1 * 1000, $3 * 1000}'; }
printf '%-34s %s\n' /bin/true "$(time_of /bin/true)"
printf '%-34s %s\n' "empty program, no libraries" "$(time_of "$tmp/none")"
printf '%-34s %s\n' "std::string, shared libstdc++" "$(time_of "$tmp/stdcxx_shared")"
printf '%-34s %s\n' "std::string, static libstdc++" "$(time_of "$tmp/stdcxx_static")"
printf '%-34s %s\n' "empty program, all libraries" "$(time_of "$tmp/all")"
for drop in "${libs[@]}"; do
    printf '%-34s %s\n' "empty program, all but ${drop#-l}" "$(time_of "$tmp/without${drop#-l}")"
done
printf '%-34s %s\n' "dedstream --version" "$(time_of "$bin" --version)"
