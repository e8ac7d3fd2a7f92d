#!/usr/bin/env bash
# Runs every test: the packages' gtests and rostests (catkin_make run_tests), then the
# top-level pytest suite; exits non-zero when any test fails (catkin_test_results), and
# prints a closing "N passed, N failed" line.
set -uo pipefail
source "$(dirname "$0")/../scripts/env.sh"
WS="$SSG_TOP/catkin_ws"
RESULTS="$WS/build/test_results"
rm -rf "$RESULTS"
mkdir -p "$WS/logs" "$RESULTS/top"
# Tests get a reach-volume cache of their own, so that a run never depends on an old one.
export SSG_CACHE_DIR="$WS/build/test_cache"
rm -rf "$SSG_CACHE_DIR"

echo "[test] building and running the packages' tests (log: catkin_ws/logs/run_tests.log)"
(cd "$WS" && catkin_make run_tests -j2 -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON) \
  > "$WS/logs/run_tests.log" 2>&1
build_rc=$?
if [ $build_rc -ne 0 ]; then
  tail -n 60 "$WS/logs/run_tests.log"
  echo "[test] catkin_make run_tests failed to build or run (exit $build_rc)"
fi

echo "[test] top-level tests (pytest test/)"
python3 -m pytest -q "$SSG_TOP/test" "$SSG_TOP/src/ssg_task/test/unit" --junitxml="$RESULTS/top/pytest.xml" -p no:cacheprovider
pytest_rc=$?

echo "[test] results"
catkin_test_results --verbose "$RESULTS" > "$WS/logs/test_results.log" 2>&1
results_rc=$?
grep -E "^(Summary|  )|Failure|failure|error" "$WS/logs/test_results.log" | grep -v "^  *$" | tail -n 40
# The closing line in the form CI reads, "N passed, N failed", counted from the result
# files (catkin_test_results counts a gtest file's suites twice).
python3 - "$RESULTS" <<'PY'
import glob, sys, xml.etree.ElementTree as ET
tests = failed = skipped = 0
for f in sorted(glob.glob(sys.argv[1] + "/**/*.xml", recursive=True)):
    try:
        root = ET.parse(f).getroot()
    except ET.ParseError:
        failed += 1  # a result file that does not parse is a failure
        continue
    for s in ([root] if root.tag == "testsuite" else root.findall("testsuite")):
        tests += int(s.get("tests", 0))
        failed += int(s.get("failures", 0)) + int(s.get("errors", 0))
        skipped += int(s.get("skipped", 0) or 0) + int(s.get("disabled", 0) or 0)
print(f"tests: {tests - failed - skipped} passed, {failed} failed, {skipped} skipped")
PY
if [ $build_rc -ne 0 ] || [ $pytest_rc -ne 0 ] || [ $results_rc -ne 0 ]; then
  echo "[test] FAILED"
  exit 1
fi
echo "[test] all passed"
