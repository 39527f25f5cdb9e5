#!/usr/bin/env bash
# The built wheel, installed into fresh virtual environments in a temporary directory
# outside the repository (so nothing is imported from the source tree):
#   1. with every extra ([all]): the CLI simulates the Introduction's example, runs the
#      formal check adm-preservation, and every README command (.ci/readme_commands.py);
#   2. bare (no extras, --no-deps; the package has no dependencies): blank_traffic.spec
#      imports with no numpy present, simulate --random fails in one line naming the
#      engine extra, exit status 2, and every README command either runs (it needs only
#      the spec) or exits 2 in one line naming its extra (.ci/readme_commands.py).
# Usage: .ci/wheel-check.sh [WHEEL]   (default: the newest dist/*.whl; PYTHON picks python)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"
PY="${PYTHON:-python3}"
WHEEL="${1:-$(ls -t dist/blank_traffic-*.whl 2>/dev/null | head -n 1)}"
if [ -z "$WHEEL" ] || [ ! -f "$WHEEL" ]; then
    echo "wheel-check: no wheel in dist/; run make dist first" >&2
    exit 1
fi
WHEEL="$(cd "$(dirname "$WHEEL")" && pwd)/$(basename "$WHEEL")"
TMP="$(mktemp -d "${TMPDIR:-/tmp}/blank-traffic-wheel.XXXXXX")"
trap 'rm -rf "$TMP"' EXIT
cd "$TMP"
fail() { echo "wheel-check: $*" >&2; exit 1; }

echo "wheel-check: $(basename "$WHEEL") with [all] in $TMP/full"
"$PY" -m venv "$TMP/full"
"$TMP/full/bin/python" -m pip install --quiet --disable-pip-version-check "$WHEEL[all]"
got="$("$TMP/full/bin/blank-traffic" simulate 01..1. --a 1/2 --steps 3)"
want=$'01..1.\na.1..0\n1..1.0\n.1..0a'
[ "$got" = "$want" ] || fail "simulate printed '$got', expected the Introduction's example"
"$TMP/full/bin/blank-traffic" prove adm-preservation | tee "$TMP/prove.txt"
grep -q "proved" "$TMP/prove.txt" || fail "prove adm-preservation did not say proved"
"$PY" "$ROOT/.ci/readme_commands.py" "$TMP/full/bin" full "$ROOT/README.md" \
    || fail "a README command failed with every extra installed"

echo "wheel-check: bare $(basename "$WHEEL") in $TMP/bare"
"$PY" -m venv "$TMP/bare"
"$TMP/bare/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps "$WHEEL"
"$TMP/bare/bin/python" - <<'PYCODE'
import importlib.util
import sys

assert importlib.util.find_spec("numpy") is None, "numpy is importable in the bare venv"
import blank_traffic.spec as spec

x = spec.parse("01..1.", "1/2")
assert spec.render(spec.step(x, "1/2"), "1/2") == "a.1..0"
assert str(spec.time_average_velocity(x, "1/2")) == "1/2"
assert not {"numpy", "z3", "sympy"} & set(sys.modules), sorted(sys.modules)
print("wheel-check: blank_traffic.spec imports and steps with the standard library only")
PYCODE
set +e
"$TMP/bare/bin/blank-traffic" simulate --random 3 10 --a 1/2 >"$TMP/out.txt" 2>"$TMP/err.txt"
status=$?
set -e
[ "$status" -eq 2 ] || fail "simulate --random without numpy exited $status, expected 2"
[ "$(wc -l <"$TMP/err.txt")" -eq 1 ] || fail "expected one line on stderr, got: $(cat "$TMP/err.txt")"
grep -q "blank-traffic\[engine\]" "$TMP/err.txt" || fail "the error does not name the engine extra"
[ ! -s "$TMP/out.txt" ] || fail "simulate --random printed to stdout"
echo "wheel-check: without numpy: $(cat "$TMP/err.txt")"
"$PY" "$ROOT/.ci/readme_commands.py" "$TMP/bare/bin" bare "$ROOT/README.md" \
    || fail "a README command failed in the bare install"
echo "wheel-check: ok"
