#!/usr/bin/env bash
# Installs the build to a temporary prefix, builds a consumer project against it in Release
# (NDEBUG) with find_package(salamander), and runs it and the README's C++ example; then has the installed salamander-sim
# load an out-of-tree plugin by path and `prescribed` by name from the install prefix.
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
# The README's C++ example (the fenced block after its readme-example marker), without its
# #include lines, becomes the body of a main() (readme_example.cpp).
awk '/<!-- readme-example:/ {mark = 1; next} mark && /^```cpp/ {on = 1; next} on && /^```/ {exit}
     on && !/^#include/ {print}' "$src/README.md" > "$tmp/readme_example_body.inc"
[ -s "$tmp/readme_example_body.inc" ] || { echo "no readme-example block in README.md"; exit 1; }
# The README's plugin example (the fenced block after its readme-plugin marker) as it stands,
# built as the plugin `constant` with the helper and run below.
awk '/<!-- readme-plugin:/ {mark = 1; next} mark && /^```cpp/ {on = 1; next} on && /^```/ {exit}
     on {print}' "$src/README.md" > "$tmp/readme_plugin.cpp"
[ -s "$tmp/readme_plugin.cpp" ] || { echo "no readme-plugin block in README.md"; exit 1; }
cmake -S "$src/tests/consumer" -B "$tmp/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" -DREADME_EXAMPLE_BODY="$tmp/readme_example_body.inc" \
  -DREADME_PLUGIN="$tmp/readme_plugin.cpp" > "$tmp/configure.log"
cmake --build "$tmp/build" > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
grep -q -- "-DNDEBUG" "$tmp/build/compile_commands.json" 2>/dev/null || \
  grep -rq -- "-DNDEBUG" "$tmp/build/build.ninja"
"$tmp/build/consumer"
"$tmp/build/readme_example"
unset SALAMANDER_PLUGIN_PATH SALAMANDER_CONFIG_PATH
cd "$tmp"
sim="$tmp/prefix/bin/salamander-sim"
"$sim" --version
"$sim" --config standing --controller "$tmp/build/consumer_plugin.so" \
  --set controller.consumer_plugin.level=0.05 --duration 0.2 --summary-json "$tmp/out.json" 2> "$tmp/err1.log"
grep -q "\"status\": \"ok\"" "$tmp/out.json"
grep -q "consumer_plugin.so" "$tmp/err1.log"
# The README's plugin, by path, with its parameter.
"$sim" --config standing --controller "$tmp/build/constant.so" --set controller.constant.level=0.05 \
  --duration 0.1 --summary-json "$tmp/out-readme.json" 2> "$tmp/err3.log" || { cat "$tmp/err3.log"; exit 1; }
grep -q "\"status\": \"ok\"" "$tmp/out-readme.json"
echo "README plugin: ok"
# `prescribed` by name: the installed library searches only its own prefix.
"$sim" --config standing --controller prescribed --print-config > "$tmp/print.txt"
grep -q "# controller 'prescribed' from $tmp/prefix/lib/salamander/plugins/prescribed.so" "$tmp/print.txt"
# The Python package installed with the library (share/salamander/python): its compiled module
# finds the installed libsalamander (RPATH) and the library its plugins and configs.
if [ -n "${SALAMANDER_TEST_PYTHON:-}" ]; then
  PYTHONPATH="$tmp/prefix/share/salamander/python" $SALAMANDER_TEST_PYTHON -c "
import salamander, salamander._core as core
assert core.__file__.startswith('$tmp/prefix/'), core.__file__
t = salamander.Trial('standing', duration_s=0.05)
assert t.run()['status'] == 'ok'
print('installed Python package: ok')"
fi
# The same project against the build tree, before any install (-Dsalamander_DIR=<build>): its
# plugin runs in the build tree's own salamander-sim.
cmake -S "$src/tests/consumer" -B "$tmp/build-tree" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -Dsalamander_DIR="$build" -DREADME_EXAMPLE_BODY="$tmp/readme_example_body.inc" > "$tmp/configure-tree.log" ||
  { cat "$tmp/configure-tree.log"; exit 1; }
cmake --build "$tmp/build-tree" > "$tmp/build-tree.log" || { cat "$tmp/build-tree.log"; exit 1; }
"$tmp/build-tree/consumer"
"$build/tools/salamander-sim" --config standing --controller "$tmp/build-tree/consumer_plugin.so" \
  --set controller.consumer_plugin.level=0.05 --duration 0.2 --summary-json "$tmp/out-tree.json" 2> "$tmp/err2.log"
grep -q "\"status\": \"ok\"" "$tmp/out-tree.json"
echo "build-tree package: ok"
echo "consumer test passed"
