#!/usr/bin/env bash
# Installed-package test (CTest: install.consumer).
# Usage: run_consumer_test.sh SOURCE_DIR BUILD_DIR [SANITIZE]
#   SOURCE_DIR  the armsim source tree (holds tests/consumer/)
#   BUILD_DIR   an already built armsim build tree
#   SANITIZE    the build's ARMSIM_SANITIZE (make test-asan): the consumer is linked with the same
#               -fsanitize=…, as any program using an instrumented static library must be
# Installs BUILD_DIR into a temporary prefix, checks that the exported targets do not depend on
# MuJoCo, then configures, builds and runs tests/consumer against that prefix alone.
set -euo pipefail

if [[ $# -lt 2 || $# -gt 3 ]]; then
  echo "usage: $0 SOURCE_DIR BUILD_DIR [SANITIZE]" >&2
  exit 2
fi
source_dir="$(cd "$1" && pwd)"
build_dir="$(cd "$2" && pwd)"
sanitize_flags=()
if [[ -n "${3:-}" ]]; then
  sanitize_flags=(-DCMAKE_CXX_FLAGS="-fsanitize=$3" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=$3")
fi

tmp="$(mktemp -d "${TMPDIR:-/tmp}/armsim-consumer.XXXXXX")"
trap 'rm -rf "${tmp}"' EXIT
prefix="${tmp}/prefix"

echo "-- installing ${build_dir} into ${prefix}"
cmake --install "${build_dir}" --prefix "${prefix}" >"${tmp}/install.log" 2>&1 || {
  cat "${tmp}/install.log" >&2
  echo "FAIL: cmake --install failed" >&2
  exit 1
}

config_file="$(find "${prefix}" -name armsimConfig.cmake -type f | head -n1)"
mapfile -t target_files < <(find "${prefix}" -name 'armsimTargets*.cmake' -type f | sort)
if [[ -z "${config_file}" || ${#target_files[@]} -eq 0 ]]; then
  echo "FAIL: armsimConfig.cmake / armsimTargets*.cmake not installed under ${prefix}" >&2
  find "${prefix}" -type f >&2
  exit 1
fi
# The package must not need MuJoCo: no code line (comments aside) of the exported targets or of
# the package config may name it — no imported mujoco target, no find_dependency(mujoco).
mujoco_lines="$(grep -inH mujoco "${target_files[@]}" "${config_file}" | grep -Ev '^[^:]*:[0-9]+:[[:space:]]*#' || true)"
if [[ -n "${mujoco_lines}" ]]; then
  echo "FAIL: the installed armsim package refers to MuJoCo; armsim::tracker must not need it:" >&2
  echo "${mujoco_lines}" >&2
  exit 1
fi
echo "-- installed package is MuJoCo-free: ${config_file#"${prefix}/"} ${target_files[*]#"${prefix}/"}"

# Only the temporary prefix (and the system, for Eigen) is searched; the build tree's package
# registry entries are ignored so the test cannot pass by finding the build tree.
echo "-- configuring the consumer project"
cmake -S "${source_dir}/tests/consumer" -B "${tmp}/build" \
  -DCMAKE_PREFIX_PATH="${prefix}" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "${sanitize_flags[@]}" \
  -DCMAKE_BUILD_TYPE=Release >"${tmp}/configure.log" 2>&1 || {
  cat "${tmp}/configure.log" >&2
  echo "FAIL: configuring tests/consumer against the installed package failed" >&2
  exit 1
}
found_dir="$(sed -n 's/^armsim_DIR:PATH=//p' "${tmp}/build/CMakeCache.txt")"
if [[ "${found_dir}" != "${prefix}"/* ]]; then
  echo "FAIL: find_package(armsim) found ${found_dir}, not the installed prefix ${prefix}" >&2
  exit 1
fi

echo "-- building the consumer project"
cmake --build "${tmp}/build" >"${tmp}/build.log" 2>&1 || {
  cat "${tmp}/build.log" >&2
  echo "FAIL: building tests/consumer against the installed package failed" >&2
  exit 1
}

echo "-- running the consumer"
"${tmp}/build/armsim_consumer"
