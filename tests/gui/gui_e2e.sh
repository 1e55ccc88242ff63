#!/usr/bin/env bash
# The real viewer window driven as a person drives it (ctest label gui; run under xvfb-run at
# 1280x720): drag a slider and see the face change, tap S twice for two new numbered PNGs, undo
# with Ctrl+Z, open a bad file and find its error in a dialog wide enough to read, close it
# with Esc, quit with Ctrl+Q. Every check compares the window's own screenshots.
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

# Drag the first pursuit-axis slider to the right: the face changes.
# (Pauses of a few frames each: the slider must see the button held at every step.)
xdotool mousemove --window "$wid" 60 140
sleep 0.5
xdotool mousedown 1
sleep 0.5
for x in 90 120 150 180 210; do xdotool mousemove --window "$wid" "$x" 140; sleep 0.3; done
sleep 0.5
xdotool mouseup 1
sleep 0.5
shoot
moved=$(changed apathy-0002.png apathy-0003.png "${face_region[@]}")
echo "slider drag changed $moved face pixels"
[ "$moved" -gt 2000 ] || { echo "the face did not change"; exit 1; }

# Ctrl+Z: the face is back as it was before the drag.
xdotool key --window "$wid" ctrl+z
sleep 0.5
shoot
back=$(changed apathy-0002.png apathy-0004.png "${face_region[@]}")
echo "after undo $back face pixels differ from before the drag"
[ "$back" -lt 50 ] || { echo "undo did not restore the face"; exit 1; }

# Ctrl+O, pick the bad file, press "open": an error dialog at least 400 px wide over the view.
# (Single clicks with pauses: a sanitizer build draws a frame in a few hundred milliseconds.)
xdotool key --window "$wid" ctrl+o
sleep 1.5
xdotool mousemove --window "$wid" 420 205 click 1  # the first entry
sleep 1
xdotool mousemove --window "$wid" 355 557 click 1  # the browser's "open" button
sleep 1.5
shoot
# The dialog's title bar (ImGui's active title colour) is the widest such run on the screen.
read -r _ width _ tx ty < <("$diff" --run apathy-0005.png 41 74 122)
echo "error dialog: title bar ${width} px wide at $tx,$ty"
# 400..600 px: wider than a line of a few words, and not the 620-px file browser still open.
[ "$width" -ge 400 ] && [ "$width" -le 600 ] && [ "$ty" -gt 150 ] && [ "$ty" -lt 450 ] || { echo "no error dialog wide enough to read"; exit 1; }
read -r _ width _ _ _ < <("$diff" --run apathy-0004.png 41 74 122)
[ "$width" -lt 400 ] || { echo "a wide title bar was there before the error"; exit 1; }
grep -q "bad.npz" "$work/config/apathy/recent.json" 2>/dev/null && { echo "a failed open went into the recent files"; exit 1; }

# Esc closes it, and the face is still the one shown before.
xdotool key --window "$wid" Escape
sleep 0.5
shoot
after=$(changed apathy-0004.png apathy-0006.png "${face_region[@]}")
echo "after Esc $after face pixels differ"
[ "$after" -lt 50 ] || { echo "the dialog did not close, or the state changed"; exit 1; }

# Ctrl+Q quits, cleanly.
xdotool key --window "$wid" ctrl+q
for _ in $(seq 50); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
if kill -0 $pid 2>/dev/null; then echo "Ctrl+Q did not quit"; exit 1; fi
wait $pid || { echo "the viewer exited with an error"; cat "$work/viewer.log"; exit 1; }
trap - EXIT
echo ok
