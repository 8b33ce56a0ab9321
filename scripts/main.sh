#!/usr/bin/env bash
# Installs dependencies (Debian 12), builds hvi in build/, and runs the main job on its defaults:
# the elastoplastic sphere-on-plate impact, output under out/sphere_on_plate/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/hvi run configs/scenes/sphere_on_plate.json
