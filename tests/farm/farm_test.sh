#!/usr/bin/env bash
# The render farm for real: brings up a single-node Slurm cluster on localhost
# (tests/farm/slurm-local-cluster.sh), submits SCENE as a 3-task array plus the video job through
# tools/slurm-submit, with task 1 crashing (a wrapper around nebula): tasks 0 and 2 complete and
# the video job is cancelled. Then, as docs/render-farm.md tells a user to, resubmits task 1 alone
# (--only 1 --video), and after deleting one frame the whole farm (--resume renders only that
# frame). Each time every frame is checked against the frame one process renders: the PNG bytes,
# the EXR pixels (oiiotool --diff) and EXR header (exrheader) but for the nebulaCommand attribute,
# which records each render's own command line; and the video (ffprobe: frames and size).
# Every wait is bounded.
#
# Usage: farm_test.sh NEBULA SLURM_SUBMIT SCENE
# Needs root (the daemons run as root), slurm-wlm + munge, ffmpeg, openimageio-tools and openexr
# (tools/install-deps). Where any is missing the test FAILS, unless NEBULA_FARM_ALLOW_SKIP=1,
# when it exits 77 (ctest: skipped).
set -euo pipefail

NEBULA=$1 SUBMIT=$2
# Resolved as slurm-submit resolves it: the EXR nebulaScene attribute records the path given.
SCENE=$(realpath "$3")
TASKS=3
WAIT_S=${NEBULA_FARM_WAIT_S:-45}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source=slurm-local-cluster.sh
source "$here/slurm-local-cluster.sh"

cannot_run() {
    if [ "${NEBULA_FARM_ALLOW_SKIP:-0}" = 1 ]; then
        echo "[farm] SKIPPED (NEBULA_FARM_ALLOW_SKIP=1): $*" >&2
        exit 77
    fi
    echo "[farm] FAILED: $* (set NEBULA_FARM_ALLOW_SKIP=1 to let this test skip where it cannot run)" >&2
    exit 1
}
fail() { echo "[farm] FAILED: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || cannot_run "needs root: slurmctld, slurmd and munged run as root here (this is uid $(id -u))"
for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol sinfo scancel python3 cmp \
            ffprobe oiiotool exrheader; do
    command -v "$tool" >/dev/null || cannot_run "'$tool' is not installed (tools/install-deps installs" \
        "slurm-wlm, munge, ffmpeg, openimageio-tools and openexr)"
done

# Never hangs: past NEBULA_FARM_BUDGET_S the watchdog sends TERM, and the EXIT trap stops the
# cluster (ctest's TIMEOUT, which kills without a trap, is kept well above this).
budget=${NEBULA_FARM_BUDGET_S:-120}
# (Its sleep is killed with it: a sleep left holding stderr would keep ctest waiting.)
(
    trap 'kill "$nap" 2>/dev/null; exit 0' TERM
    sleep "$budget" >/dev/null 2>&1 & nap=$!
    wait "$nap"
    echo "[farm] FAILED: over the ${budget} s budget, stopping" >&2
    kill -TERM $$
) &
watchdog=$!
work=$(mktemp -d /tmp/nebula-farm.XXXXXX)
cleanup() {
    local status=$?
    kill "$watchdog" 2>/dev/null || true
    farm_cluster_stop
    if [ "${NEBULA_FARM_KEEP:-0}" = 1 ]; then echo "[farm] kept $work" >&2; else rm -rf "$work"; fi
    exit $status
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
t0=$SECONDS

farm_cluster_start "$work/cluster" || cannot_run "the single-node Slurm cluster did not start (logs above)"

stem=$(basename "$SCENE" .toml)

# The states of the jobs slurm-submit printed ("array ID", "video ID"), one word per job or
# array task, sorted: "0:COMPLETED 1:FAILED 2:COMPLETED video:CANCELLED".
job_states() {
    local kind id line task state words=()
    while read -r kind id; do
        while read -r line; do
            state=$(grep -oE 'JobState=[A-Z_]+' <<<"$line") || state="JobState=?"
            task=$(grep -oE 'ArrayTaskId=[0-9]+' <<<"$line") || task=""
            if [ "$kind" = array ]; then words+=("${task#ArrayTaskId=}:${state#JobState=}")
            else words+=("$kind:${state#JobState=}"); fi
        done < <(timeout 10 scontrol -o show job "$id" 2>/dev/null)
    done <<<"$SUBMITTED"
    printf '%s\n' "${words[@]}" | sort | paste -sd' ' -
}

# Submits through slurm-submit and waits for the jobs (bounded); sets SUBMITTED (what it printed)
# and JOBS (the ids, comma-separated). The jobs must end in the states EXPECT names (default:
# every one COMPLETED). $@: extra slurm-submit options.
submit_and_wait() {
    SUBMITTED=$("$SUBMIT" "$SCENE" --out "$work/farm" --tasks $TASKS --job-name farmtest \
        --nebula "${SUBMIT_NEBULA:-$NEBULA}" "$@") || fail "tools/slurm-submit failed"
    sed 's/^/[farm] submitted: /' <<<"$SUBMITTED" >&2
    JOBS=$(awk '{print $2}' <<<"$SUBMITTED" | paste -sd, -)
    [ -n "$JOBS" ] || fail "tools/slurm-submit printed no job ids"
    local deadline=$((SECONDS + WAIT_S)) left
    while :; do
        left=$(timeout 10 squeue -h -j "$JOBS" -o '%i %T %r' 2>/dev/null) || left="(squeue failed)"
        [ -z "$left" ] && break
        if [ $SECONDS -ge $deadline ]; then
            echo "[farm] still queued or running after ${WAIT_S} s:" >&2; echo "$left" >&2
            tail -n 20 "$work"/farm/slurm-logs/* >&2 2>/dev/null || true
            farm_cluster_logs
            fail "the jobs did not finish within ${WAIT_S} s"
        fi
        sleep 0.5
    done
    local states expect=${EXPECT:-}
    states=$(job_states)
    if [ -z "$expect" ]; then
        expect=$(tr ' ' '\n' <<<"$states" | sed 's/:.*/:COMPLETED/' | paste -sd' ' -)
    fi
    if [ "$states" != "$expect" ]; then
        tail -n 30 "$work"/farm/slurm-logs/* >&2 2>/dev/null || true
        fail "jobs $JOBS ended as '$states', expected '$expect'"
    fi
    echo "[farm] jobs $JOBS: $states" >&2
}

# The frames as one process renders them.
timeout 60 "$NEBULA" render "$SCENE" --out "$work/ref" --quiet || fail "the single-process reference render failed"
ref_files=$(cd "$work/ref" && ls "$stem"_*.png "$stem"_*.exr | sort)
expected=$(($(timeout 10 "$NEBULA" info "$SCENE" | sed -nE 's/^animation: ([0-9]+) frames?.*/\1/p') * 2))
[ "$(wc -l <<<"$ref_files")" = "$expected" ] || fail "the reference render wrote $(wc -l <<<"$ref_files") files, expected $expected"

# exrheader without the nebulaCommand attribute (the command line of the render that wrote it).
exr_header() { exrheader "$1" | sed -e '/^file .*:$/d' -e '/^nebulaCommand /d'; }
compare() {
    local what=$1 f
    local got
    got=$(cd "$work/farm" && ls "$stem"_*.png "$stem"_*.exr 2>/dev/null | sort || true)
    [ "$got" = "$ref_files" ] || fail "$what: the farm's files differ from the reference's:
$(diff <(echo "$ref_files") <(echo "$got") || true)"
    # EXR pixels: one oiiotool for every pair (a process per pair costs ~0.5 s each here).
    local diffs=(--fail 0 --warn 0) pairs=0
    for f in $ref_files; do
        case "$f" in
        *.png) cmp "$work/ref/$f" "$work/farm/$f" >&2 || fail "$what: $f differs from the single-process render" ;;
        *.exr)
            diffs+=("$work/ref/$f" "$work/farm/$f" --diff); pairs=$((pairs + 1))
            diff <(exr_header "$work/ref/$f") <(exr_header "$work/farm/$f") >&2 ||
                fail "$what: the EXR header of $f differs from the single-process render's (beyond nebulaCommand)" ;;
        esac
    done
    local report
    report=$(oiiotool "${diffs[@]}" 2>&1) ||
        fail "$what: EXR pixels differ from the single-process render's: $(grep -B1 -A8 -m1 'error' <<<"$report")"
    [ "$(grep -c '^PASS$' <<<"$report")" = "$pairs" ] ||
        fail "$what: oiiotool compared fewer EXRs than there are: $report"
    echo "[farm] $what: all $(wc -l <<<"$ref_files") frame files equal to the single-process render's" \
         "(PNG bytes; EXR pixels and header but nebulaCommand)" >&2
}
# The number of frames the task logs of job $1 say --resume kept, summed.
kept_by() {
    sed -nE 's/^\[render\] --resume: ([0-9]+) of [0-9]+ frame.*/\1/p' "$work"/farm/slurm-logs/farmtest-"$1"_*.out |
        awk '{n += $1} END {print n + 0}'
}

frames=$((expected / 2))
# A nebula that crashes on task 1's frames (4-7) and renders the others as nebula does.
cat >"$work/crashing-nebula" <<EOF
#!/usr/bin/env bash
for a in "\$@"; do [ "\$a" = 4-7 ] && { echo "crashing-nebula: pretend crash on frames 4-7" >&2; exit 1; }; done
exec $(printf %q "$NEBULA") "\$@"
EOF
chmod +x "$work/crashing-nebula"

# The farm with a task that fails: the others complete, the video job is cancelled (never run).
t1=$SECONDS
SUBMIT_NEBULA=$work/crashing-nebula EXPECT="0:COMPLETED 1:FAILED 2:COMPLETED video:CANCELLED" \
    submit_and_wait --video "$stem.mp4"
echo "[farm] with task 1 failing: done in $((SECONDS - t1)) s" >&2
[ ! -e "$work/farm/$stem.mp4" ] || fail "a video was encoded although task 1 failed"
ls "$work/farm/${stem}"_000[4-7].* >/dev/null 2>&1 && fail "the failed task left frames"

# Resubmitting just that task, with the video: every frame, the video.
t1=$SECONDS
submit_and_wait --only 1 --video "$stem.mp4"
echo "[farm] task 1 resubmitted and video encoded in $((SECONDS - t1)) s" >&2
array=${JOBS%%,*}
[ "$(kept_by "$array")" = 0 ] || fail "--only 1: the task kept frames it had not rendered"
compare "task 1 resubmitted"
mp4=$work/farm/$stem.mp4
[ -s "$mp4" ] || fail "the video job wrote no $mp4"
probe=$(ffprobe -v error -count_frames -select_streams v:0 \
    -show_entries stream=width,height,nb_read_frames -of csv=p=0 "$mp4") || fail "ffprobe cannot read $mp4"
size=$(sed -nE 's/^ *width *= *([0-9]+).*/\1/p' "$SCENE"),$(sed -nE 's/^ *height *= *([0-9]+).*/\1/p' "$SCENE")
[ "$probe" = "$size,$frames" ] || fail "$mp4: ffprobe says width,height,frames = $probe, expected $size,$frames"
echo "[farm] $stem.mp4: $probe (width,height,frames)" >&2

# One frame lost (its PNG), the whole farm resubmitted: --resume renders that frame alone.
rm -f "$work/farm/${stem}_0009.png"
submit_and_wait
array=${JOBS%%,*}
[ "$(kept_by "$array")" = $((frames - 1)) ] ||
    fail "whole farm resubmitted: --resume kept $(kept_by "$array") frames, expected $((frames - 1))"
compare "whole farm resubmitted for one lost frame"

echo "[farm] passed in $((SECONDS - t0)) s" >&2
