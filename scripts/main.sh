#!/usr/bin/env bash
# Installs dependencies (Debian 12), builds hvi in build/, and runs the main job on its defaults:
# the ballistic limit curve of the project's Whipple shield (configs/campaigns/whipple.json,
# 14 velocities), stored in hvi.db; the curve in out/campaign/whipple/ble.{json,svg}. Run again, it
# reuses every stored run (and resumes an interrupted campaign).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/hvi campaign configs/campaigns/whipple.json --db hvi.db
