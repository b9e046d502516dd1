#!/usr/bin/env bash
# expect_clean.sh OUTDIR EXPECTED_EXIT REGEX COMMAND [ARGS...]: as expect.sh, with OUTDIR made
# empty first and COMMAND run under `timeout 60`, so that a hang fails the test (exit 124)
# instead of stalling the suite. Afterwards OUTDIR must hold only complete files: no temporary
# (*.partial-*) and, when the command failed, nothing at all.
outdir=$1; shift
expected=$1
rm -rf -- "$outdir" && mkdir -p -- "$outdir" || exit 1
regex=$2
output=$(timeout 60 "${@:3}" 2>&1); status=$?
if [ "$status" != "$expected" ]; then
    [ "$status" = 124 ] && echo "it hung (timeout after 60 s)"
    echo "expected exit $expected, got $status from: ${*:3}"; echo "$output"; exit 1
fi
if ! grep -qE -- "$regex" <<<"$output"; then
    echo "output does not match /$regex/ for: ${*:3}"; echo "$output"; exit 1
fi
leftovers=$(find "$outdir" -mindepth 1 -name '*.partial-*' 2>/dev/null)
if [ -n "$leftovers" ]; then echo "temporaries left behind: $leftovers"; exit 1; fi
if [ "$status" != 0 ] && [ -n "$(ls -A -- "$outdir")" ]; then
    echo "a failed command left files in $outdir:"; ls -la -- "$outdir"; exit 1
fi
echo "ok: exit $status, output matches /$regex/, $outdir clean"
