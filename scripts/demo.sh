#!/usr/bin/env bash
# The main job: set up, build (Release) and run arapedit on the built-in cactus demo.
# With a display it opens the editor; headless it deforms the demo session with the CLI and
# renders rest and deformed pictures through OSMesa.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Ninja}"  # for a new build tree; an existing one keeps its own
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target arapedit
if [ -n "${DISPLAY:-}" ] && [ -z "${ARAPEDIT_HEADLESS:-}" ]; then
  exec ./build/src/apps/arapedit assets/cactus.session.json
fi
mkdir -p build/demo
./build/src/apps/arapedit deform --session assets/cactus.session.json -o build/demo/cactus_deformed.obj
if ./build/src/apps/arapedit render --help >/dev/null 2>&1; then
  ./build/src/apps/arapedit render --session assets/cactus.session.json -o build/demo/cactus_rest.png --show-handles
  ./build/src/apps/arapedit render --session assets/cactus.session.json --deformed -o build/demo/cactus_deformed.png --show-handles
  echo "demo: pictures in build/demo/cactus_rest.png and build/demo/cactus_deformed.png"
fi
