#!/usr/bin/env bash
# The Python part of CI (called by .ci/run after the release build of the
# CLI): a fresh venv with what a fresh machine lacks, the wheel built by
# maturin in release into the workspace's target/, and the pytest suite,
# which compares the bindings with target/release/leanest.
set -euo pipefail
cd "$(dirname "$0")/.."
py_start=$(date +%s)
venv=target/ci-venv
rm -rf "$venv"
if ! python3 -m venv "$venv" 2>/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq python3-venv >/dev/null
  rm -rf "$venv"
  python3 -m venv "$venv"
fi
# Spark runs on a JVM: Debian's Java 17 runtime where none is installed.
if ! command -v java >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # Debian 12 has 17; a later release only its default (21).
  apt-get install -y -qq openjdk-17-jre-headless >/dev/null ||
    apt-get install -y -qq default-jre-headless >/dev/null
fi
"$venv/bin/python" -m pip install -q --upgrade pip
"$venv/bin/python" -m pip install -q maturin pytest numpy pandas pyarrow pyspark
echo "venv and packages: $(( $(date +%s) - py_start )) s"
rm -rf target/wheels
"$venv/bin/maturin" build --release --locked -m python/Cargo.toml -o target/wheels -i "$venv/bin/python"
"$venv/bin/python" -m pip install -q --force-reinstall --no-deps target/wheels/leanest-*.whl
echo "venv, packages and wheel: $(( $(date +%s) - py_start )) s"
# From the repo root, so python/leanest (without the built module) does not
# shadow the installed package.
LEANEST_CLI="$PWD/target/release/leanest" PYSPARK_PYTHON="$PWD/$venv/bin/python" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider -W ignore::FutureWarning python/tests
echo "Python part of CI: $(( $(date +%s) - py_start )) s"
