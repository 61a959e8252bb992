#!/usr/bin/env bash
# `armsim render`, `armsim plot` and `armsim run --video` end to end, headless (DISPLAY unset):
# a 2 s run renders at 320x240 to an MP4 whose codec, pixel format, size, frame count and duration
# ffprobe confirms; its frames are not blank and differ; --still writes a PNG that decodes; plots
# decode; bad input exits 2 with one line naming the file; unwritable output and a missing ffmpeg
# exit 3.
# Usage: render_cli_test.sh ARMSIM SOURCE_DIR
set -uo pipefail
unset DISPLAY
armsim=$1
src=$(cd "$2" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/../cli_lib.sh"
probe() {  # probe FILE ENTRY → one ffprobe stream field
  ffprobe -v error -select_streams v:0 -count_frames -show_entries "stream=$2" \
    -of default=nokey=1:noprint_wrappers=1 "$1"
}
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }

for sub in render plot; do
  run "$armsim" $sub --help
  check "help $sub exits 0" test "$rc" -eq 0
  check "help $sub prints usage" grep -q -i "usage" "$tmp/out"
done

# the 2 s run, rendered at 320x240, 30 fps
run "$armsim" run "$src/tests/render/render_2s.yaml" -o "$tmp/run" -q
check "2 s run exits 0" test "$rc" -eq 0
run "$armsim" render "$tmp/run" -o "$tmp/v.mp4" --width 320 --height 240 --fps 30
check "render exits 0" test "$rc" -eq 0
check "render reports progress on stderr" grep -q "frame 60/60 (100%)" "$tmp/err"
check "mp4 written" test -s "$tmp/v.mp4"
check "no partial file left" test ! -e "$tmp/v.mp4.partial"
check "codec is h264" test "$(probe "$tmp/v.mp4" codec_name)" = h264
check "pixel format is yuv420p" test "$(probe "$tmp/v.mp4" pix_fmt)" = yuv420p
check "width is 320" test "$(probe "$tmp/v.mp4" width)" = 320
check "height is 240" test "$(probe "$tmp/v.mp4" height)" = 240
check "60 frames" test "$(probe "$tmp/v.mp4" nb_read_frames)" = 60
dur=$(ffprobe -v error -show_entries format=duration -of default=nokey=1:noprint_wrappers=1 "$tmp/v.mp4")
check "duration 2.0 s (got $dur)" near "$dur" 2.0 0.04

# frames not blank: every frame's luma spans a wide range; frames differ: many distinct hashes
ffmpeg -v error -i "$tmp/v.mp4" -vf "signalstats,metadata=print:key=lavfi.signalstats.YMIN:file=-" \
  -f null - 2>/dev/null | grep -o 'YMIN=[0-9]*' | cut -d= -f2 >"$tmp/ymin"
ffmpeg -v error -i "$tmp/v.mp4" -vf "signalstats,metadata=print:key=lavfi.signalstats.YMAX:file=-" \
  -f null - 2>/dev/null | grep -o 'YMAX=[0-9]*' | cut -d= -f2 >"$tmp/ymax"
check "signalstats for 60 frames" test "$(wc -l <"$tmp/ymax")" -eq 60
check "no blank frame (luma range > 100 on every frame)" \
  awk 'NR == FNR { lo[FNR] = $1; next } { if ($1 - lo[FNR] <= 100) bad = 1 } END { exit bad }' \
  "$tmp/ymin" "$tmp/ymax"
ffmpeg -v error -i "$tmp/v.mp4" -f framemd5 - 2>/dev/null | grep -v '^#' | awk -F, '{ print $NF }' \
  >"$tmp/md5"
check "frames differ over time" test "$(sort -u "$tmp/md5" | wc -l)" -ge 30

# --still: a PNG that decodes, with the size asked for
run "$armsim" render "$tmp/run" --still 1.0 -o "$tmp/f.png" --width 320 --height 240 --camera top
check "still exits 0" test "$rc" -eq 0
check "still is a png" test "$(probe "$tmp/f.png" codec_name)" = png
check "still width" test "$(probe "$tmp/f.png" width)" = 320
check "still decodes" ffmpeg -v error -i "$tmp/f.png" -f rawvideo -pix_fmt rgb24 "$tmp/f.rgb"
check "still decodes to 320x240x3 bytes" test "$(stat -c %s "$tmp/f.rgb")" -eq 230400
run "$armsim" render "$tmp/run" --still 99 -o "$tmp/g.png" --width 320 --height 240
check "still outside the run exits 2" test "$rc" -eq 2
check "still outside the run says so" grep -q "outside the run" "$tmp/err"

# every camera, orbit, high quality, a comparison ghost: all render (short and small)
for cam in front side top follow; do
  run "$armsim" render "$tmp/run" --still 0.5 -o "$tmp/c_$cam.png" --width 320 --height 240 \
    --camera "$cam" --orbit
  check "camera $cam renders" test "$rc" -eq 0 -a -s "$tmp/c_$cam.png"
done
run "$armsim" render "$tmp/run" --still 0.5 -o "$tmp/hq.png" --width 320 --height 240 --quality high \
  --compare "$tmp/run"
check "high quality with a comparison renders" test "$rc" -eq 0 -a -s "$tmp/hq.png"

# plots
run "$armsim" plot "$tmp/run" -o "$tmp/plots" --width 600 --height 400
check "plot exits 0" test "$rc" -eq 0
for p in position_error orientation_error table2 wrist_path; do
  check "plot $p is a png" test "$(probe "$tmp/plots/$p.png" codec_name)" = png
done

# run --video
run "$armsim" run "$src/tests/render/render_2s.yaml" -o "$tmp/runv" -q --video
check "run --video exits 0" test "$rc" -eq 0
check "run --video writes video.mp4" test "$(probe "$tmp/runv/video.mp4" codec_name)" = h264

# bad input: exit 2, one line naming the file
run "$armsim" render "$tmp/nothing_here"
check "missing run folder exits 2" test "$rc" -eq 2
check "missing run folder: one line naming it" \
  test "$(wc -l <"$tmp/err")" -eq 1 -a -n "$(grep "nothing_here" "$tmp/err")"
mkdir -p "$tmp/broken" && cp "$tmp/run/metrics.json" "$tmp/broken/"
head -c 300 "$tmp/run/timeseries.csv" >"$tmp/broken/timeseries.csv"
run "$armsim" render "$tmp/broken" -o "$tmp/b.mp4"
check "malformed timeseries exits 2" test "$rc" -eq 2
check "malformed timeseries names the file" grep -q "broken/timeseries.csv" "$tmp/err"
check "malformed timeseries: one line" test "$(wc -l <"$tmp/err")" -eq 1
run "$armsim" plot "$tmp/broken"
check "plot of a malformed folder exits 2" test "$rc" -eq 2
run "$armsim" render "$tmp/run" --width 321 -o "$tmp/odd.mp4"
check "odd width exits 2" test "$rc" -eq 2
run "$armsim" render "$tmp/run" --camera sideways
check "unknown camera exits 2" test "$rc" -eq 2

# output cannot be written: exit 3
touch "$tmp/a_file"
run "$armsim" render "$tmp/run" -o "$tmp/a_file/v.mp4" --width 320 --height 240
check "unwritable output exits 3" test "$rc" -eq 3
check "unwritable output names it" grep -q "a_file/v.mp4" "$tmp/err"
ARMSIM_FFMPEG=/nonexistent/ffmpeg run "$armsim" render "$tmp/run" -o "$tmp/x.mp4" --width 320 --height 240
check "missing ffmpeg exits 3" test "$rc" -eq 3
check "missing ffmpeg is said clearly" grep -q "ffmpeg not found" "$tmp/err"
ARMSIM_FFMPEG=/bin/false run "$armsim" render "$tmp/run" -o "$tmp/y.mp4" --width 320 --height 240
check "dying ffmpeg exits 3" test "$rc" -eq 3
check "dying ffmpeg leaves no file" test ! -e "$tmp/y.mp4" -a ! -e "$tmp/y.mp4.partial"

echo "render_cli_test: $passes passed, $fails failed"
test "$fails" -eq 0
