#!/usr/bin/env bash
# expect_output.sh OUTPUT EXPECTED_EXIT REGEX COMMAND [ARGS...]: a test that makes a file other
# tests read. OUTPUT is deleted first, so that a run which fails to write it cannot pass on the
# file an earlier run left; then as expect.sh, and afterwards OUTPUT must exist.
output=$1; shift
rm -f -- "$output"
bash "$(dirname "$0")/expect.sh" "$@" || exit 1
if [ ! -f "$output" ]; then
    echo "not written: $output"; exit 1
fi
echo "ok: wrote $output"
