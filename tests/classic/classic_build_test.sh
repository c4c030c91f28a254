#!/usr/bin/env bash
# The assignment's two command lines, verbatim, build the classic program in
# its own folder with no warning at all; so do they with -D FLOAT=double.
# Each binary then renders a small image of the committed teapot.
set -u
classic_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$classic_dir"/*.cc "$classic_dir"/*.h "$classic_dir"/teapot.obj "$work"/
cd "$work" || exit 1
failures=0
for precision in "" "-D FLOAT=double"; do
  for command in \
    "g++ -Wall -pedantic -std=c++11 -march=native -mfpmath=sse -msse -O3 -D OPTIMIZED_INTERSECTS raytracer.cc statistics.cc kdtree.cc" \
    "g++ -Wall -pedantic -std=c++11 -march=native -mfpmath=sse -msse -O3 -D OPTIMIZED_INTERSECTS -D USE_KDTREE raytracer.cc statistics.cc kdtree.cc"; do
    line="$command${precision:+ $precision}"
    rm -f a.out
    output=$($line 2>&1)
    if [ $? -ne 0 ] || [ -n "$output" ] || [ ! -x a.out ]; then
      echo "FAILED: $line"; echo "$output"; failures=$((failures + 1)); continue
    fi
    expected_type=${precision:+double}
    stats=$(./a.out --no_ppm --width 32 --height 32 2>&1 >/dev/null)
    if ! grep -q "FLOAT: ${expected_type:-float} " <<<"$stats" || ! grep -q "intersection tests: [1-9]" <<<"$stats"; then
      echo "FAILED to run: $line"; echo "$stats"; failures=$((failures + 1)); continue
    fi
    echo "ok: $line"
  done
done
exit $failures
