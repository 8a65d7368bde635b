# Sourced by CLI tests (not a test itself: CTest runs only *_test.sh): record comparisons.

# near A B TOL: records A and B (space-separated numbers; anything after a '#' is a comment)
# have the same count and each pair of numbers is within TOL. On a mismatch, says which on
# stderr and returns 1.
near() {
    python3 - "$1" "$2" "$3" <<'PY'
import sys
a, b = ([float(x) for x in r.split('#')[0].split()] for r in sys.argv[1:3])
tol = float(sys.argv[3])
if len(a) != len(b):
    sys.exit(f"near: {len(a)} numbers against {len(b)}")
bad = [(i + 1, x, y) for i, (x, y) in enumerate(zip(a, b)) if abs(x - y) > tol]
if bad:
    sys.exit(f"near: differ by more than {tol} (position, value, wanted): {bad}")
PY
}
