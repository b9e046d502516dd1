#!/usr/bin/env bash
# expect_no_output.sh OUTPUT EXPECTED_EXIT REGEX COMMAND [ARGS...]: as expect.sh, and afterwards
# neither OUTPUT nor a temporary beside it (OUTPUT.partial-*) may exist: a failed command must
# leave nothing behind.
output=$1; shift
rm -f -- "$output"
bash "$(dirname "$0")/expect.sh" "$@" || exit 1
leftovers=$(ls -d -- "$output" "$output".partial-* 2>/dev/null)
if [ -n "$leftovers" ]; then
    echo "left behind after failure: $leftovers"; exit 1
fi
echo "ok: nothing left under $output"
