#!/usr/bin/env bash
# The Python package svcvv (python/, docs/python.md; issue 14):
#  1. python3 -m pytest python/tests against build/host/libsvcvv.so: the
#     same outputs as msisim --out-format exact (Fusion, EuRoC, a ridegen
#     ride with video; fixed bit for bit, double within 1e-12), the lab's In1
#     vertical test, the streaming Model, the VVP, the readers, bad inputs,
#     and the worked examples of docs/python.md (python/examples/);
#  2. the same tests under build/asan/libsvcvv.so (ASan + UBSan preloaded
#     into Debian's python3, leak detection on; tests/python_lsan.supp hides
#     only what Python and NumPy themselves keep at exit), no report allowed;
#     and a run that leaks a svcvv_t on purpose must be reported, so the
#     suppressions cannot hide the library's leaks;
#  3. pip install --no-build-isolation --no-deps --no-index --target DIR
#     ./python (offline): the build step runs make lib and ships
#     libsvcvv.so in the package, which then loads and gives the in-tree
#     result; a copy of python/ away from the repository installs without
#     the library, says so, and then needs SVCVV_LIB.
# Prints "python: N passed, N failed" (each pytest test counts once per run).
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
PY=/usr/bin/python3 # Debian's, with python3-numpy and python3-pytest (make deps)
export SVCVV_TOOLS=${TOOLS:-build/host}

if make -j2 lib lib-asan build/host/msisim build/host/ridegen >"$tmp/make.log" 2>&1; then ok; else
    bad "make lib lib-asan build/host/msisim build/host/ridegen: $(tail -n 5 "$tmp/make.log")"
    finish python; exit 1
fi

# pytest's summary "N passed[, M failed]" into the counts; LABEL for messages
count() {
    local label=$1 rc=$2 log=$3 p f
    p=$(tail -n 1 "$log" | grep -oE '[0-9]+ passed' | grep -oE '[0-9]+'); p=${p:-0}
    f=$(tail -n 1 "$log" | grep -oE '[0-9]+ (failed|errors?)' | awk '{ n += $1 } END { print n + 0 }')
    echo "  pytest ($label): $(tail -n 1 "$log" | sed 's/=//g; s/^ *//; s/ *$//')"
    pass=$((pass + p))
    if [ "$rc" != 0 ] || [ "$f" != 0 ]; then
        fail=$((fail + (f > 0 ? f : 1)))
        grep -E '^(FAILED|ERROR)|^E ' "$log" | head -n 30 >&2
    fi
}
PYTEST=("$PY" -m pytest -q -p no:cacheprovider python/tests)

# 1. the host library
env -u SVCVV_LIB "${PYTEST[@]}" -s >"$tmp/host.log" 2>&1; count "build/host/libsvcvv.so" $? "$tmp/host.log"
grep -oE '  (fixed|double) MSI_SVC at.*|  camera_320x240.*' "$tmp/host.log"

# 2. under ASan + UBSan, leaks included
mkdir -p "$tmp/san"
asan() {
    SVCVV_LIB=build/asan/libsvcvv.so \
    LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)" \
    ASAN_OPTIONS="detect_leaks=1:malloc_context_size=2:log_path=$tmp/san/$1" \
    LSAN_OPTIONS="suppressions=$PWD/tests/python_lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$tmp/san/$1.ubsan" "${@:2}"
}
# (not the examples: matplotlib's and joblib's own C code is not what this checks)
asan asan "${PYTEST[@]}" --ignore python/tests/test_examples.py >"$tmp/asan.log" 2>&1; count "build/asan/libsvcvv.so, ASan + UBSan" $? "$tmp/asan.log"
if ls "$tmp/san"/asan* >/dev/null 2>&1; then
    for f in "$tmp/san"/asan*; do bad "sanitizer report $f: $(head -n 30 "$f")"; done
else ok; fi
asan leak env PYTHONPATH=python "$PY" -c 'import svcvv._lib as L; L.lib().svcvv_new()' >/dev/null 2>&1
if grep -qs 'svcvv_new' "$tmp/san"/leak.*; then ok; else bad "a leaked svcvv_t was not reported (suppressions too wide?)"; fi

# 3. pip install, offline, into a directory
had_build=0; [ -e python/build ] && had_build=1
had_info=0; [ -e python/svcvv.egg-info ] && had_info=1
if env -u SVCVV_LIB "$PY" -m pip install --no-build-isolation --no-deps --no-index --target "$tmp/site" \
        ./python >"$tmp/pip.log" 2>&1; then ok; else bad "pip install: $(tail -n 10 "$tmp/pip.log")"; fi
[ -f "$tmp/site/svcvv/libsvcvv.so" ] && ok || bad "pip install: no svcvv/libsvcvv.so in the package"
grep -q 'svcvv-.*-linux_x86_64.whl\|svcvv-.*-linux_.*\.whl' "$tmp/pip.log" && ok || bad "the wheel is not tagged for this platform: $(grep -o 'filename=[^ ]*' "$tmp/pip.log")"
cat >"$tmp/same.py" <<'EOF'
import hashlib, sys, numpy as np, svcvv
out = svcvv.run(*svcvv.read_imu(sys.argv[1], format="xio"), no_camera_vv="upright")
print(svcvv.library_path())
print(hashlib.sha256(np.asarray([out[c] for c in svcvv.columns()], np.float64).tobytes()).hexdigest())
EOF
F=tests/data/fusion_sensor_data_slice.csv
inst=$(cd "$tmp" && env -u SVCVV_LIB PYTHONPATH="$tmp/site" "$PY" "$tmp/same.py" "$OLDPWD/$F" 2>&1)
tree=$(env -u SVCVV_LIB PYTHONPATH=python "$PY" "$tmp/same.py" "$F" 2>&1)
[ "$(echo "$inst" | head -n 1)" = "$tmp/site/svcvv/libsvcvv.so" ] && ok || bad "installed package loads $inst"
[ "$(echo "$tree" | head -n 1)" = "$PWD/build/host/libsvcvv.so" ] && ok || bad "in-tree package loads $tree"
[ -n "$inst" ] && [ "$(echo "$inst" | tail -n 1)" = "$(echo "$tree" | tail -n 1)" ] && ok || bad "installed and in-tree runs differ"
echo "  pip install --target: $(grep -o 'filename=[^ ]*' "$tmp/pip.log"), loads $(echo "$inst" | head -n 1 | sed "s|$tmp|\$tmp|")"
# a copy of python/ alone: installed without the library, which it says; SVCVV_LIB then
mkdir -p "$tmp/alone" && cp -r python "$tmp/alone/" && rm -rf "$tmp/alone/python/build" "$tmp/alone/python/svcvv.egg-info"
if (cd "$tmp/alone" && env -u SVCVV_LIB "$PY" -m pip install --no-build-isolation --no-deps --no-index \
        -v --target "$tmp/site2" ./python) >"$tmp/pip2.log" 2>&1; then ok; else bad "pip install of a copy: $(tail -n 10 "$tmp/pip2.log")"; fi
grep -q 'WITHOUT libsvcvv.so' "$tmp/pip2.log" && ok || bad "the copy's install does not say it has no library"
[ ! -e "$tmp/site2/svcvv/libsvcvv.so" ] && ok || bad "the copy's install has a library"
msg=$(cd "$tmp" && env -u SVCVV_LIB PYTHONPATH="$tmp/site2" "$PY" -c 'import svcvv; svcvv.columns()' 2>&1)
echo "$msg" | grep -q 'ImportError: svcvv: libsvcvv.so not found; tried: .*SVCVV_LIB' && ok || bad "no library: $msg"
msg=$(cd "$tmp" && SVCVV_LIB="$OLDPWD/build/host/libsvcvv.so" PYTHONPATH="$tmp/site2" "$PY" -c 'import svcvv; print(len(svcvv.columns()))' 2>&1)
[ "$msg" = 14 ] && ok || bad "SVCVV_LIB with the copy: $msg"
[ "$had_build" = 1 ] || rm -rf python/build
[ "$had_info" = 1 ] || rm -rf python/svcvv.egg-info
finish python
