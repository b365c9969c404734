#!/usr/bin/env bash
# Writes docs/results.md: lrc's measured figures, each with the command that
# gave it, its wall-clock time, the date and the machine. Run it from anywhere
# (`docs/results.sh`); it builds lrc in release first. Nothing here is typed
# by hand: to change a figure, change lrc and run this again.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked --quiet --bin lrc
export LRC_NO_PROGRESS=1
out=docs/results.md
tmp=$(mktemp)
work=$(mktemp -d)
trap 'rm -rf "$tmp" "$work"' EXIT

# A figure: a title, an optional filter (a grep -E pattern for the lines worth
# keeping, or "" for all), then the command (`lrc` is the release build).
figure() {
  local title=$1 filter=$2
  shift 2
  local start end status=0 text
  start=$(date +%s.%N)
  text=$("$@" 2>&1) || status=$?
  end=$(date +%s.%N)
  if [ -n "$filter" ]; then text=$(grep -E "$filter" <<<"$text" || true); fi
  {
    echo "### $title"
    echo
    echo '```text'
    echo "\$ ${*/#target\/release\/lrc/lrc}"
    echo "$text"
    echo '```'
    printf '%s, exit %d, %.1f s wall-clock.\n\n' "$(date -u +%Y-%m-%d)" "$status" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')"
  } >>"$tmp"
}
lrc=target/release/lrc

{
  echo "# Results"
  echo
  echo "Written by \`docs/results.sh\` on $(date -u '+%Y-%m-%d %H:%M UTC'), lrc $(git describe --always --dirty 2>/dev/null || echo '?'),"
  echo "on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(free -g | awk '/Mem:/ {print $2}') GiB),"
  echo "load average $(cut -d' ' -f1-3 /proc/loadavg) when it started. Each figure gives its command;"
  echo "speed figures vary with the load. Benchmarks (\`cargo bench\`) are not run here."
  echo
} >"$tmp"

echo "## The main job" >>"$tmp"; echo >>"$tmp"
figure "Compiling demos/ (people, corrections and the taught files)" "" \
  $lrc compile demos/ -o "$work/rules.lr"
figure "The same bytes as the committed rules/demos.lr" "" cmp "$work/rules.lr" rules/demos.lr

echo "## Flat floor" >>"$tmp"; echo >>"$tmp"
for table in rules/demos.lr rules/eastward.lr; do
  figure "$table, sequential, 2..16 × 2..16" "^success" \
    $lrc eval "$table" --rect 2..16x2..16
  figure "$table, random, 2..8 × 2..8, seeds 0..9" "^success" \
    $lrc eval "$table" --scheduler random --seeds 10
  figure "$table, random, 2..8 × 2..8, seeds 30..49 (run by nothing else)" "^success" \
    $lrc eval "$table" --scheduler random --seeds 20 --seed 30
  figure "$table, shapes that are not rectangles (shapes/)" "^success|^(sequential|random):" \
    $lrc eval "$table" --worlds shapes --scheduler sequential,random --seeds 10
done

echo "## Obstacle courses" >>"$tmp"; echo >>"$tmp"
mkdir -p "$work/obstacles"
cp courses/*.world "$work/obstacles/"
for table in rules/demos.lr rules/eastward-obstacles.lr; do
  figure "$table, the obstacle courses at the top of courses/, both schedulers, 10 seeds" "^success|^(sequential|random):" \
    $lrc eval "$table" --worlds "$work/obstacles" --scheduler sequential,random --seeds 10
  figure "$table, 100 generated courses nothing was taught on" "^success|^(sequential|random):|disconnected" \
    $lrc eval "$table" --generated 100 --generated-seed 1 --scheduler sequential,random --seeds 5
done

echo "## Tunnels and platforms (courses/tunnels: the tunnels 7 and 10 long, held out; courses/platforms; the main job taught on neither)" >>"$tmp"; echo >>"$tmp"
for table in rules/demos.lr rules/eastward-obstacles.lr; do
  for task in tunnels platforms; do
    figure "$table, courses/$task, both schedulers, 10 seeds" "^success|^(sequential|random):" \
      $lrc eval "$table" --worlds "courses/$task" --scheduler sequential,random --seeds 10
  done
done

echo "## The terrain gait (terrain/, beside the main job: people, the planner and the repair teacher)" >>"$tmp"; echo >>"$tmp"
figure "the terrain table (docs/guide/teaching.md)" "^(model|rules|windows) " \
  $lrc compile demos/ terrain/ --c 1000 --gamma 0.03 --rect 2..8x2..8 --worlds courses/teach -o "$work/terrain.lr"
figure "the terrain table, courses/tunnels (held out), both schedulers, 10 seeds" "^success|^(sequential|random):" \
  $lrc eval "$work/terrain.lr" --worlds courses/tunnels --scheduler sequential,random --seeds 10
figure "the terrain table, flat 2..16 x 2..16, sequential" "^success|^sequential:" \
  $lrc eval "$work/terrain.lr" --rect 2..16x2..16
figure "the terrain table, the obstacle courses at the top of courses/, both schedulers, 10 seeds" "^success|^(sequential|random):" \
  $lrc eval "$work/terrain.lr" --worlds "$work/obstacles" --scheduler sequential,random --seeds 10

echo "## Checks" >>"$tmp"; echo >>"$tmp"
for table in rules/demos.lr rules/eastward.lr rules/eastward-obstacles.lr; do
  figure "lrc check $table" "^[0-9]+ rules|^guard|^hazard" $lrc check "$table"
done
figure "lrc verify rules/demos.lr on 2..3 × 2..4" "" $lrc verify rules/demos.lr --rect 2..3x2..4

echo "## Emitted C" >>"$tmp"; echo >>"$tmp"
if command -v arm-none-eabi-gcc >/dev/null; then
  for table in demos eastward; do
    for shape in chain packed; do
      $lrc emit "rules/$table.lr" --c --shape "$shape" -o "$work/$table-$shape.c" >/dev/null
      arm-none-eabi-gcc -std=c99 -Wall -Wextra -Werror -pedantic -mcpu=cortex-m0 -mthumb -Os \
        -c "$work/$table-$shape.c" -o "$work/$table-$shape.o"
      figure "rules/$table.lr as a $shape on a Cortex-M0 (-Os): the object's text in bytes" "" \
        arm-none-eabi-size "$work/$table-$shape.o"
    done
  done
else
  echo "(arm-none-eabi-gcc is not installed here: the Cortex-M0 sizes were not measured.)" >>"$tmp"
fi

mv "$tmp" "$out"
trap 'rm -rf "$work"' EXIT
echo "wrote $out"
