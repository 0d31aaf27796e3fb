#!/usr/bin/env bash
# The include direction of the layers (tests/check_layers.py), after a
# self-test that made-up violations are caught.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
python3 tests/check_layers.py --selftest >"$tmp/self" 2>&1 && ok || bad "self-test: $(cat "$tmp/self")"
python3 tests/check_layers.py >"$tmp/out" 2>&1 && ok || bad "$(grep FAIL "$tmp/out")"
grep -E '^check_layers: ' "$tmp/out" | sed 's/^check_layers:/check_layers: includes checked:/'
finish check_layers
