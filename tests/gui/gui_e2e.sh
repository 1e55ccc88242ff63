#!/usr/bin/env bash
# The real viewer window driven as a person drives it (ctest label gui; run under xvfb-run at
# 1280x720): drag a slider and see the face change, tap S twice for two new numbered PNGs, undo
# with Ctrl+Z, open a bad file and find its error in a dialog wide enough to read, close it
# with Esc, quit with Ctrl+Q. Every check compares the window's own screenshots. Then the panels
# in windows of 1280 x 720 and 800 x 600: nothing cut at their edges.
# usage: gui_e2e.sh APATHY_VIEWER PNG_REGION_DIFF WORK_DIR
set -euo pipefail
viewer="$1" diff="$2" work="$3"
command -v xdotool >/dev/null || { echo "xdotool is not installed (scripts/install-deps.sh installs it)"; exit 1; }
rm -rf "$work" && mkdir -p "$work/run" "$work/config"
cd "$work/run"
export XDG_CONFIG_HOME="$work/config"  # recent files go here, not to the user's
printf 'not a model\n' > bad.npz

"$viewer" >"$work/viewer.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
wid=$(timeout 30 xdotool search --sync --onlyvisible --name '^apathy$' | head -1)
[ -n "$wid" ] || { echo "no viewer window"; exit 1; }
xdotool windowmove "$wid" 0 0
sleep 3  # the first frames and the person thumbnails

wait_for() {  # wait_for FILE: until the viewer has written it (10 s at most)
  for _ in $(seq 100); do [ -s "$1" ] && { sleep 0.3; return 0; }; sleep 0.1; done
  echo "$1 was never written"; ls -la; exit 1
}
shots=0
shoot() {  # shoot: press S, wait for the next numbered screenshot, set $shot to its name
  shots=$((shots + 1))
  shot=$(printf 'apathy-%04d.png' "$shots")
  xdotool key --window "$wid" s
  wait_for "$shot"
}
changed() {  # changed A B X Y W H -> the number of pixels that differ
  "$diff" "$1" "$2" "$3" "$4" "$5" "$6" | awk '{print $2}'
}
face_region=(360 40 560 640)  # between the panels at 1280x720

# S twice: two taps, two new files, numbered, nothing refused or replaced.
shoot
shoot
[ "$(ls apathy-*.png | wc -l)" -eq 2 ] || { echo "expected exactly two screenshots"; ls; exit 1; }
echo "S twice: apathy-0001.png apathy-0002.png"

# Drag the first pursuit-axis slider (y = 157, below the model's lines and the axes' caption)
# to the right: the face changes.
# (Pauses of a few frames each: the slider must see the button held at every step.)
xdotool mousemove --window "$wid" 60 157
sleep 0.5
xdotool mousedown 1
sleep 0.5
for x in 90 120 150 180 210; do xdotool mousemove --window "$wid" "$x" 157; sleep 0.3; done
sleep 0.5
xdotool mouseup 1
sleep 0.5
shoot
moved=$(changed apathy-0002.png apathy-0003.png "${face_region[@]}")
echo "slider drag changed $moved face pixels"
[ "$moved" -gt 2000 ] || { echo "the face did not change"; exit 1; }

# Ctrl+Z: the face is back as it was before the drag.
# (Screenshots until it shows: a sanitizer build under load draws a frame in about a second.)
xdotool key --window "$wid" ctrl+z
for _ in $(seq 20); do
  sleep 0.5
  shoot
  back=$(changed apathy-0002.png "$shot" "${face_region[@]}")
  [ "$back" -lt 50 ] && break
done
echo "after undo $back face pixels differ from before the drag"
[ "$back" -lt 50 ] || { echo "undo did not restore the face"; exit 1; }

title_run() {  # title_run PNG -> width of the widest active title bar (ImGui's colour) in it
  "$diff" --run "$1" 41 74 122 | awk '{print $2}'
}
seen_title() {  # seen_title MIN MAX TRIES: screenshots until a title bar MIN..MAX px wide shows
  for _ in $(seq "$3"); do
    shoot
    width=$(title_run "$shot")
    if [ "$width" -ge "$1" ] && [ "$width" -le "$2" ]; then return 0; fi
    sleep 0.5
  done
  return 1
}
wait_for_title() {  # wait_for_title MIN MAX: the same, failing the test after about 20 s
  seen_title "$1" "$2" 40 || { echo "no title bar $1..$2 px wide appeared (last $width px in $shot)"; exit 1; }
}
before_dialog="$shot"
[ "$(title_run "$before_dialog")" -lt 400 ] || { echo "a wide title bar was there before the error"; exit 1; }

# Ctrl+O opens the file browser (620 px wide); pick the bad file and press its "open" button:
# an error dialog 400..600 px wide (wide enough to read; the browser is gone).
xdotool key --window "$wid" ctrl+o
wait_for_title 610 640
# (A sanitizer build draws a frame in about a second here and has dropped a click: a second try.)
for attempt in 1 2 3; do
  xdotool mousemove --window "$wid" 420 205 click 1  # the first entry
  sleep 1
  xdotool mousemove --window "$wid" 355 557 click 1  # the browser's "open" button
  seen_title 400 600 12 && break
  [ "$attempt" -lt 3 ] || { echo "no error dialog 400..600 px wide appeared (last $width px in $shot)"; exit 1; }
done
read -r _ width _ tx ty < <("$diff" --run "$shot" 41 74 122)
echo "error dialog: title bar ${width} px wide at $tx,$ty"
[ "$ty" -gt 150 ] && [ "$ty" -lt 450 ] || { echo "the error dialog is not in the middle of the window"; exit 1; }
grep -q "bad.npz" "$work/config/apathy/recent.json" 2>/dev/null && { echo "a failed open went into the recent files"; exit 1; }

# Esc closes it, and the face is still the one shown before.
xdotool key --window "$wid" Escape
wait_for_title 0 399
sleep 0.5  # the modal's dimming fades out
shoot
after=$(changed "$before_dialog" "$shot" "${face_region[@]}")
echo "after Esc $after face pixels differ"
[ "$after" -lt 50 ] || { echo "the dialog did not close, or the state changed"; exit 1; }

# Quick taps in a text field: Ctrl+click the first axis slider, type a value, tap Enter (xdotool
# presses and releases within one frame). The field must leave edit mode, or the S after it would
# be typed into the field instead of taking a screenshot.
xdotool mousemove --window "$wid" 100 157
sleep 0.3
xdotool keydown ctrl click 1 keyup ctrl
sleep 0.5
xdotool type --window "$wid" "4"
xdotool key --window "$wid" Return
sleep 0.5
shoot
typed=$(changed "$before_dialog" "$shot" "${face_region[@]}")
echo "a typed axis value and a quick Enter: the field closed, and $typed face pixels changed"
[ "$typed" -gt 500 ] || { echo "the typed value did not reach the face"; exit 1; }

# At rest: left alone, the window sleeps until an event comes (at most 2% of a core over 3 s,
# once the person thumbnails are made: up to 40 s of tries), and still answers the next key.
cpu_ticks() { awk '{print $14 + $15}' "/proc/$pid/stat"; }
rest_limit=$(( $(getconf CLK_TCK) * 3 * 2 / 100 ))
for attempt in $(seq 13); do
  before_ticks=$(cpu_ticks); sleep 3; used=$(( $(cpu_ticks) - before_ticks ))
  [ "$used" -le "$rest_limit" ] && break
  [ "$attempt" -lt 13 ] || { echo "the window never rests: $used CPU ticks over 3 s (limit $rest_limit)"; exit 1; }
done
echo "at rest: $used CPU ticks over 3 s (limit $rest_limit)"
shoot
echo "and it answers S at once: $shot"

# Ctrl+Q quits, cleanly.
xdotool key --window "$wid" ctrl+q
for _ in $(seq 50); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
if kill -0 $pid 2>/dev/null; then echo "Ctrl+Q did not quit"; exit 1; fi
wait $pid || { echo "the viewer exited with an error"; cat "$work/viewer.log"; exit 1; }
trap - EXIT

# The panels in real windows of 1280 x 720 and 800 x 600, with the Fit photo panel open and fitted
# where dlib and its example photos are installed: no widget or label cut at a panel's edge, from
# ImGui's own draw lists of the frame (viewer/ui/layout_check.hpp).
photo=/usr/share/doc/libdlib19.1/examples/faces/2008_001322.jpg
photo_options=()
if [ -f "$photo" ] && "$viewer" --help | grep -q -- --fit-photo; then photo_options=(--photo "$photo" --fit-photo); fi
for size in 1280x720 800x600; do
  "$viewer" --size "$size" "${photo_options[@]}" --screenshot "$work/layout_$size.png" --check-layout --frames 4 \
    >"$work/layout_$size.log" 2>&1 || { echo "panels cut at $size:"; cat "$work/layout_$size.log"; exit 1; }
  grep "^layout at" "$work/layout_$size.log"
done
echo ok
