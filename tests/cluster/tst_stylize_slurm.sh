#!/bin/bash
# The shipped array job (resources/slurm/stylize-array.sbatch) on a loopback Slurm: three tasks over
# short CMU clips (two of the same name in different folders) and a broken file write the same files,
# byte for byte, as one 'stylize --batch' process, and the broken file is in a failed-K.csv.
# Skips (77) where slurm-wlm, munge or the CMU clips of assimp-testmodels are missing.
#
# Environment: MOTIONSTYLE (the program), MS_SOURCE_DIR, MS_ASSIMP_MODELS, MS_TEST_OUTPUT.

set -u
here=$(cd "$(dirname "$0")" && pwd)
loopback=$here/slurm_loopback.sh
script=$MS_SOURCE_DIR/resources/slurm/stylize-array.sbatch
bound=300 # seconds for each wait

"$loopback" available || exit $?
cmu=$MS_ASSIMP_MODELS/BVH
if [ ! -f "$cmu/01_01.bvh" ] || [ ! -f "$cmu/01_03.bvh" ]; then
    echo "tst_stylize_slurm: skipped: no CMU clips in $cmu (package assimp-testmodels)" >&2
    exit 77
fi

failures=0
check() { # DESCRIPTION COMMAND...
    if "${@:2}"; then
        echo "PASS: $1"
    else
        echo "FAIL: $1"
        failures=$((failures + 1))
    fi
}

work=$MS_TEST_OUTPUT/stylize_slurm
rm -rf "$work"
mkdir -p "$work/clips/a" "$work/clips/b" "$work/clips/c"
# The first FRAMES frames of a BVH file (the header's frame count rewritten).
cut_bvh() { # IN FRAMES OUT
    awk -v n="$2" '
        motion && /^Frames:/ { print "Frames: " n; next }
        motion && /^Frame Time:/ { print; data = 1; next }
        data { if (k++ < n) print; next }
        { print } /^MOTION/ { motion = 1 }' "$1" >"$3"
}
cut_bvh "$cmu/01_01.bvh" 240 "$work/clips/a/01_01.bvh"
cut_bvh "$cmu/01_03.bvh" 240 "$work/clips/b/01_01.bvh" # the same name in another folder
cut_bvh "$cmu/01_01.bvh" 300 "$work/clips/c/walk.bvh"
printf 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n' >"$work/clips/broken.bvh"
common=(--prior --samples 2 --seed 5)

timeout "$bound" "$MOTIONSTYLE" stylize --batch "$work/clips" "${common[@]}" --threads 1 -o "$work/one" 2>"$work/one.log"
status=$?
check "one process: exit status 3 (one clip failed)" test "$status" = 3

cd "$work" || exit 1
export MOTIONSTYLE
timeout "$bound" "$loopback" run bash -c 'echo "$SLURM_LOOPBACK" >"$0/cluster"
    sbatch --wait --array=0-2 --output="$0/task-%a.out" "$1" "$0/clips" "${@:2}" -o "$0/array" >/dev/null' \
    "$work" "$script" "${common[@]}"
status=$?
check "array job: sbatch --wait gives the highest task status, 3" test "$status" = 3
cluster=$(cat "$work/cluster")
check "the harness removed its cluster folder" test -n "$cluster" -a ! -e "$cluster"
for k in 0 1 2; do
    check "task $k wrote its summary line" grep -Eq "^stylize: [0-9]+ clips? in " "$work/task-$k.out"
done

files_of() { (cd "$1" && find . -type f ! -name 'failed*.csv' | sort); }
expected=$(printf './%s\n' a/01_01_prior_s5.bvh a/01_01_prior_s6.bvh b/01_01_prior_s5.bvh b/01_01_prior_s6.bvh \
    c/walk_prior_s5.bvh c/walk_prior_s6.bvh | sort)
check "one process: two samples of each good clip, under the clip's folder" test "$(files_of "$work/one")" = "$expected"
check "array job: the same file set" test "$(files_of "$work/array")" = "$expected"
same=1
for f in $(files_of "$work/one"); do
    cmp -s "$work/one/$f" "$work/array/$f" || { echo "differs: $f"; same=0; }
done
check "array job: every file equals the one-process run's, byte for byte" test "$same" = 1

check "one process: failed.csv lists the broken clip only" \
    test "$(tail -n +2 "$work/one/failed.csv" | cut -d, -f1)" = "$work/clips/broken.bvh"
rows=$(for k in 0 1 2; do tail -n +2 "$work/array/failed-$k.csv"; done)
check "array job: one failed-K.csv per task" test -f "$work/array/failed-0.csv" -a -f "$work/array/failed-1.csv" \
    -a -f "$work/array/failed-2.csv"
check "array job: the failed rows equal the one-process run's" test "$rows" = "$(tail -n +2 "$work/one/failed.csv")"
# Index 0 in path order (a/, b/, broken.bvh, c/) is a/01_01.bvh, so broken.bvh (index 2) is task 2's.
check "array job: the broken clip is task 2's (index 2 of the sorted list)" grep -q broken.bvh "$work/array/failed-2.csv"

echo "tst_stylize_slurm: $failures failed"
[ "$failures" = 0 ]
