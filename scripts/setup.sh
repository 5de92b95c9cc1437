#!/usr/bin/env bash
# lnss set-up on a fresh Debian 12 machine (as root, or with sudo available).
#
#   bash scripts/setup.sh run    # install dependencies, build (Release), run the main job
#   bash scripts/setup.sh test   # install dependencies, build, run the whole test suite
#   bash scripts/setup.sh deps   # only install the Debian packages (and CesiumJS from npm into web/)
#   bash scripts/setup.sh build  # only configure and build
#   bash scripts/setup.sh fuzz   # build the libFuzzer targets with clang and run each briefly
#   bash scripts/setup.sh sanitize  # the whole test suite built with ASan + UBSan (GCC), run
#
# Options (environment): BUILD_DIR (default build; build-asan for 'sanitize'), JOBS (default:
# all cores), LNSS_WITH_FIXTURE_TOOLS=1 also installs the Python oracles that regenerate test fixtures,
# LNSS_WITH_FUZZ=1 also installs clang's libFuzzer runtime (implied by 'fuzz'),
# FUZZ_SECONDS (default 10) is how long 'fuzz' runs each target; 0 replays the seeds only.
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ ${1:-} == sanitize ]]; then BUILD_DIR=${BUILD_DIR:-build-asan}; fi
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

# Every dependency is a Debian 12 package, found by CMake (find_package / pkg-config).
PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev            # linear algebra
  libboost-dev             # Boost.Odeint adaptive integrators (header-only)
  liberfa-dev              # time scales, leap seconds, IAU 2006/2000A, analytic Sun/Moon
  libswe-dev swe-basic-data swetest  # Swiss Ephemeris (JPL DE431) backend and its files
  libtomlplusplus-dev      # scene files
  libcli11-dev             # command line
  nlohmann-json3-dev       # JSON outputs
  libxml2-dev              # the XML form of CCSDS OEM
  libhdf5-dev python3-h5py  # columnar timeline output (--format hdf5) and its test
  zlib1g-dev               # gzipped RINEX
  libssl-dev               # SHA-256 of every loaded input (provenance)
  libembree-dev libtbb-dev  # Embree 3 ray queries, TBB threads
  libcgal-dev libgmp-dev libmpfr-dev  # CGAL mesh checks, repair, simplification, AABB tree
  libassimp-dev            # OBJ / PLY / STL / glTF mesh import
  libgtest-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin  # lnss study across machines (mpirun)
  gnuplot-nox fonts-dejavu-core  # the study's figures
  chromium                 # tests: the study report opened headless (screenshot)
  rtklib                   # data: GPS TLEs of 2020-12-01 and the PRN/SVN/block table
  libosmesa6-dev           # render/: off-screen OpenGL (Mesa llvmpipe, no display or GPU)
  libfreetype-dev fonts-dejavu-core  # render/: labels (FreeType, DejaVu Sans)
  libpng-dev libstb-dev    # render/: PNG output (libpng), JPEG texture maps (stb_image)
  xplanet-images openuniverse-common  # render/: Earth and Moon texture maps
  pybind11-dev python3-pybind11 python3-numpy  # the lnss Python package (python/, docs/python.md)
  python3-pytest python3-matplotlib  # its tests and examples (python3-pandas: optional DataFrames)
)
if [[ ${LNSS_WITH_FIXTURE_TOOLS:-0} == 1 ]]; then
  PACKAGES+=(python3-erfa python3-astropy python3-sgp4 python3-numpy python3-poliastro)
fi
if [[ ${LNSS_WITH_FUZZ:-0} == 1 ]]; then
  PACKAGES+=(clang libclang-rt-14-dev)
fi

as_root() { if [[ $(id -u) == 0 ]]; then "$@"; else sudo "$@"; fi; }

deps() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}"
    as_root apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
  else
    echo "setup: all ${#PACKAGES[@]} Debian packages present"
  fi
}

web_deps() {
  # The offline 3D viewer's CesiumJS (web/package.json pins it, package-lock.json fixes every
  # file): web/node_modules/cesium/Build/Cesium, which `lnss export --viewer` and `lnss study`
  # copy next to the page. Skipped when it is already installed at the locked version.
  # npm from Debian (nodejs + npm) unless one is on PATH already (e.g. NodeSource's nodejs,
  # which ships npm and conflicts with Debian's npm package).
  if ! command -v npm > /dev/null; then
    as_root apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nodejs npm || true
  fi
  command -v node > /dev/null || { echo "setup: no node/npm: the 3D viewer will lack CesiumJS" >&2; return 0; }
  local want have
  want=$(node -p "require('./web/package.json').dependencies.cesium")
  have=$(node -p "try { require('./web/node_modules/cesium/package.json').version } catch (e) { '' }")
  if [[ -f web/node_modules/cesium/Build/Cesium/Cesium.js && $have == "$want" ]]; then
    echo "setup: CesiumJS $have present (web/node_modules)"
  else
    echo "setup: npm ci --prefix web (CesiumJS $want for the 3D viewer)"
    # Without the npm registry the rest still builds and runs: the viewer page is written
    # without Cesium (with a warning) and its headless-Chromium test skips.
    npm ci --prefix web --no-audit --no-fund --loglevel=error ||
      echo "setup: npm ci failed (no npm registry?): the 3D viewer will lack CesiumJS" >&2
  fi
}

build() {
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
  cmake --build "$BUILD_DIR" -j "$JOBS"
  install_python_path
}

install_python_path() {
  # `import lnss` for the system Python: one line, the build's python folder, in a .pth file of
  # its site-packages (docs/python.md). Rebuilding updates the package in place.
  [[ -d $BUILD_DIR/python/lnss ]] || return 0
  local site dir
  site=$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')
  dir=$(cd "$BUILD_DIR/python" && pwd)
  as_root mkdir -p "$site"
  echo "$dir" | as_root tee "$site/lnss.pth" > /dev/null
  echo "setup: lnss Python package: $site/lnss.pth -> $dir"
}

run_main() {
  # The main job: the paper's case study on the default scene (4 orbits x 5 clocks x m = 1, 5,
  # 30, 60 over 61 days) into out/study: results.json, tables.md, plots/, report.html; and the
  # four LNSS trajectories as CCSDS OEM.
  "$BUILD_DIR"/bin/lnss check scenes/paper.toml > /dev/null
  mkdir -p out/paper
  "$BUILD_DIR"/bin/lnss orbit --scene scenes/paper.toml --out out/paper/lnss.oem > out/paper/orbit_summary.json
  "$BUILD_DIR"/bin/lnss study --scene scenes/paper.toml --out out/study
  echo "setup: the study is in out/study (report.html, results.json, tables.md, plots/); trajectories in out/paper/lnss.oem"
}

run_tests() {
  ctest --test-dir "$BUILD_DIR" -j "$JOBS" --output-on-failure
}

sanitize() {
  # Every library, test and the lnss binary with -fsanitize=address,undefined and no recovery
  # (cmake/lnss.cmake); Debug (asserts on) at -O1 with line tables only (-g1: about 30 % less
  # compile time than -g, still file:line in the reports); no benchmarks. ctest gives each test
  # the sanitizer options and cmake/lsan.supp (third-party leaks only). Two tests at a time: ASan
  # multiplies memory, and several suites start lnss (and mpirun) themselves. Left out: the one
  # benchmark-size test, Ldem4.ThreeHundredThousandTriangleMeshTiming (it times checkMesh and
  # simplify on a 300 000-triangle terrain: 25 s in Release, about 9 min under the sanitizers, a
  # fifth of the suite); the same code runs under the sanitizers on smaller meshes in the other
  # Ldem4, MeshCheck and TerrainMoon tests.
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
    -DCMAKE_C_FLAGS_DEBUG="-O1 -g1" -DLNSS_SANITIZE=address,undefined -DLNSS_BUILD_BENCHMARKS=OFF \
    -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE
  cmake --build "$BUILD_DIR" -j "$JOBS"
  ctest --test-dir "$BUILD_DIR" -j 2 --output-on-failure -E '^Ldem4\.ThreeHundredThousandTriangleMeshTiming$'
}

fuzz_smoke() {
  # Every parser's fuzz target, built with clang + ASan/UBSan, run from the seeds in fuzz/seeds.
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DLNSS_BUILD_FUZZERS=ON -DLNSS_BUILD_TESTS=OFF -DLNSS_BUILD_BENCHMARKS=OFF
  cmake --build build-fuzz -j "$JOBS" --target fuzz_all
  local corpus
  corpus=$(mktemp -d)
  for seeds in fuzz/seeds/*/; do
    local name
    name=$(basename "$seeds")
    mkdir -p "$corpus/$name"
    cp "$seeds"* "$corpus/$name/"
    local rc=0
    if [[ ${FUZZ_SECONDS:-10} == 0 ]]; then
      # Replay only: every seed once, deterministic (what CI runs).
      echo "setup: fuzz_$name replaying $(ls "$seeds" | wc -l) seeds"
      build-fuzz/bin/fuzz_"$name" -print_final_stats=1 "$seeds"* > "$corpus/$name.log" 2>&1 || rc=$?
    else
      echo "setup: fuzz_$name for ${FUZZ_SECONDS:-10} s"
      build-fuzz/bin/fuzz_"$name" -max_total_time="${FUZZ_SECONDS:-10}" -max_len=8192 \
        -print_final_stats=1 "$corpus/$name" > "$corpus/$name.log" 2>&1 || rc=$?
    fi
    grep -E "^stat::number_of_executed_units" "$corpus/$name.log" || true
    if [[ $rc != 0 ]]; then
      tail -n 40 "$corpus/$name.log" >&2
      echo "setup: fuzz_$name found a failure (exit $rc)" >&2
      exit 1
    fi
  done
  rm -rf "$corpus"
}

case "${1:-}" in
  deps) deps; web_deps ;;
  build) deps; web_deps; build ;;
  run) deps; web_deps; build; run_main ;;
  test) deps; web_deps; build; run_tests ;;
  fuzz) LNSS_WITH_FUZZ=1; PACKAGES+=(clang libclang-rt-14-dev); deps; fuzz_smoke ;;
  sanitize) deps; sanitize ;;
  *) echo "usage: bash scripts/setup.sh {run|test|deps|build|fuzz|sanitize}" >&2; exit 2 ;;
esac
