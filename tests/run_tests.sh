#!/bin/bash
# Runs every test program given on the command line (build/tests/...), two at a
# time, and prints the sum of their closing lines as "N passed, N failed".
# Usage: tests/run_tests.sh BUILD_DIR PROGRAM... ; FILTER=name limits the tests.
build="$1"; shift
logdir="$build/test-logs"
mkdir -p "$logdir" "$build/test-tmp"
jobs="${TEST_JOBS:-2}"
run_one() {
    prog="$1"
    name=$(echo "$prog" | sed 's|/|_|g')
    if INFL_TEST_TMP="$build/test-tmp" timeout "${TEST_TIMEOUT:-600}" "$prog" $FILTER > "$logdir/$name.log" 2>&1; then
        :
    else
        code=$?
        if ! tail -n 1 "$logdir/$name.log" | grep -Eq '^[0-9]+ passed, [0-9]+ failed$'; then
            echo "0 passed, 1 failed" >> "$logdir/$name.log"
            echo "  CRASH $prog (exit $code)" >> "$logdir/$name.log"
        fi
    fi
}
rm -f "$logdir"/*.log
for prog in "$@"; do
    while [ "$(jobs -r | wc -l)" -ge "$jobs" ]; do sleep 0.05; done
    run_one "$prog" &
done
wait
passed=0; failed=0
for prog in "$@"; do
    name=$(echo "$prog" | sed 's|/|_|g')
    log="$logdir/$name.log"
    echo "== $prog"
    grep -v -E '^[0-9]+ passed, [0-9]+ failed$' "$log" | grep -E 'FAIL|CRASH|^    ' || true
    line=$(grep -E '^[0-9]+ passed, [0-9]+ failed$' "$log" | tail -n 1)
    p=$(echo "$line" | sed -E 's/^([0-9]+) passed.*/\1/')
    f=$(echo "$line" | sed -E 's/.*, ([0-9]+) failed$/\1/')
    echo "   $line"
    passed=$((passed + ${p:-0})); failed=$((failed + ${f:-1}))
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
