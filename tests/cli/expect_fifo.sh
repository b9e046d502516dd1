#!/usr/bin/env bash
# expect_fifo.sh NEBULA DIR: a FIFO (and a device) where a regular file is expected, as every
# kind of input: each command must refuse it (exit 2, the message naming it) at once instead of
# blocking in open() forever (each runs under `timeout 20`: 124 means it hung), and write nothing.
nebula=$1; dir=$2
rm -rf -- "$dir" && mkdir -p -- "$dir/out" || exit 1
mkfifo "$dir/pipe" || exit 1
head='[render]
width = 16
height = 16
[camera]
position = [0.0, -10.0, 0.0]
look_at = [0.0, 0.0, 0.0]'
printf '%s\n[[nebula]]\nname = "n"\nsize_pc = 4.0\ndata = "pipe"\n' "$head" >"$dir/data.toml"
printf '%s\n[stars]\ncatalog = "pipe"\n' "$head" >"$dir/stars.toml"
printf '%s\n[milky_way]\nimage = "pipe"\n' "$head" >"$dir/sky.toml"
printf '%s\n[catalogs]\nnebulae = "pipe"\n[[nebula]]\ncatalog = "M42"\n' "$head" >"$dir/catalogue.toml"
failures=0
check() {  # check EXIT REGEX ARGS...: that exit within the timeout, output matching REGEX, nothing written
    local expected=$1 regex=$2; shift 2
    local output status
    output=$(timeout 20 "$nebula" "$@" 2>&1 </dev/null); status=$?
    if [ "$status" != "$expected" ] || ! grep -qE -- "$regex" <<<"$output"; then
        echo "FAIL (exit $status, 124 = hung; expected $expected and /$regex/): nebula $*"; echo "$output"
        failures=$((failures + 1))
    elif [ -n "$(ls -A -- "$dir/out")" ]; then
        echo "FAIL: nebula $* left files in $dir/out:"; ls -la -- "$dir/out"; failures=$((failures + 1))
    else
        echo "ok: nebula $*"
    fi
}
fifo="pipe.*(FIFO|regular file)"
check 2 "$fifo" info "$dir/pipe"
check 2 "/dev/zero.*(character device|regular file)" info /dev/zero
check 2 "$fifo" render "$dir/pipe" --out "$dir/out"
check 2 "$fifo" prep "$dir/pipe" --raw-dims 24,20,16 -o "$dir/out/raw.h5"
check 2 "$fifo" prep "$dir/pipe" -o "$dir/out/h5.h5"
check 2 "data.toml:[0-9]+:[0-9]+: nebula\[0\]\.data.*pipe" render "$dir/data.toml" --out "$dir/out"
check 2 "$fifo|stars.toml.*pipe" render "$dir/stars.toml" --out "$dir/out"
check 2 "$fifo|sky.toml.*pipe" render "$dir/sky.toml" --out "$dir/out"
check 2 "catalogue.toml.*pipe" render "$dir/catalogue.toml" --out "$dir/out"
# info reads only the headers of a scene's nebula files, and says when it cannot.
check 0 "cannot tell .*pipe: cannot open: is a FIFO" info "$dir/data.toml"
[ "$failures" = 0 ] || exit 1
echo "ok: every FIFO refused without blocking"
