#!/usr/bin/env bash
# Cost of `motive export video` (decode, draw every overlay layer, encode)
# against a plain transcode of the same video by ffmpeg with the same codec,
# measured side by side in the same run; the target is at most about 1.5x.
#   bench/overlay_bench.sh [BUILD_DIR] [WORK_DIR] [CODEC]
# CODEC is avc1 (H.264: ffmpeg's libx264 with its defaults, preset medium and
# CRF 23, as motive's writer) or mp4v (MPEG-4 part 2 at quantiser 3 on both
# sides); default: avc1. Each side runs RUNS times (default 5), alternating
# with the other so that both see the same load; the fastest run counts.
# Measured on one demo (one motive process, whose start-up is part of the
# cost, as ffmpeg's is of its), on three demos (`--all`, one process,
# against three ffmpeg runs), and on a camera-like copy of the first video
# (the synthetic sample with sensor noise added by ffmpeg's noise filter:
# real footage costs the encoder far more than the flat-shaded sample), and
# on the first demo as PNG pictures (the BOP form) against ffmpeg encoding
# the same pictures. CPU time (user + system) is given beside the wall time.
set -euo pipefail
build="${1:-build}"
work="${2:-$(mktemp -d)}"
codec="${3:-avc1}"
runs="${RUNS:-5}"
motive="$build/app/motive"
case "$codec" in
  avc1) ffmpeg_codec=libx264; ffmpeg_args=(-c:v libx264) ;;
  mp4v) ffmpeg_codec=mpeg4; ffmpeg_args=(-c:v mpeg4 -q:v 3) ;;
  *) echo "codec must be avc1 or mp4v, not $codec" >&2; exit 2 ;;
esac
command -v ffmpeg >/dev/null || { echo "ffmpeg is not installed" >&2; exit 1; }
mkdir -p "$work"
if [ ! -f "$work/kitchen/demos/000001/rgb.mp4" ]; then
  # Three demos of the sample at its default size (640x480), with video.
  "$motive" samples kitchen --out "$work/kitchen" --max-demos 3 --demos-per-task 1 >/dev/null 2>&1
fi
if [ ! -f "$work/kitchen.db" ]; then
  "$motive" import "$work/kitchen" --db "$work/kitchen.db" >/dev/null 2>&1
  "$motive" reason --all --db "$work/kitchen.db" --set planner_iterations=300 >/dev/null 2>&1
fi
video="$work/kitchen/demos/000001/rgb.mp4"
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$video")
size=$(ffprobe -v error -select_streams v:0 -show_entries stream=width,height -of csv=s=x:p=0 "$video")

best() { sort -g | head -1; }
cpu_log="$work/cpu.log"
: > "$cpu_log"
time_of() {  # seconds of wall time of the command; its CPU seconds go to cpu.log
  local start end
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$work/time.out" "$@" >/dev/null 2>&1
  end=$(date +%s.%N)
  echo "$1 $(awk '{print $1 + $2}' "$work/time.out")" >> "$cpu_log"
  echo "$end - $start" | bc -l
}
# The two sides alternate, run by run, so that both see the same load on a
# shared machine; the fastest run of each side counts.
overlay_runs=() ffmpeg_runs=() all_runs=() ffmpeg_all_runs=()
for i in $(seq "$runs"); do
  overlay_runs+=("$(time_of "$motive" export video 000001 --db "$work/kitchen.db" -o "$work/overlay.mp4" --codec "$codec" --force)")
  ffmpeg_runs+=("$(time_of ffmpeg -nostdin -y -v error -i "$video" "${ffmpeg_args[@]}" -pix_fmt yuv420p "$work/transcode.mp4")")
done
for i in $(seq "$runs"); do
  all_runs+=("$(time_of "$motive" export video --all --db "$work/kitchen.db" --out-dir "$work/all" --codec "$codec" --force)")
  ffmpeg_all_runs+=("$(time_of bash -c "for v in '$work'/kitchen/demos/*/rgb.mp4; do ffmpeg -nostdin -y -v error -i \"\$v\" ${ffmpeg_args[*]} -pix_fmt yuv420p '$work/transcode.mp4' || exit 1; done")")
done
overlay_s=$(printf '%s\n' "${overlay_runs[@]}" | best)
ffmpeg_s=$(printf '%s\n' "${ffmpeg_runs[@]}" | best)
all_s=$(printf '%s\n' "${all_runs[@]}" | best)
ffmpeg_all_s=$(printf '%s\n' "${ffmpeg_all_runs[@]}" | best)
all_frames=0
for v in "$work"/kitchen/demos/*/rgb.mp4; do
  all_frames=$((all_frames + $(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$v")))
done
startup_s=$(for i in 1 2 3; do time_of "$motive" --version; done | best)
ffmpeg_startup_s=$(for i in 1 2 3; do time_of ffmpeg -version; done | best)
out_frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$work/overlay.mp4")
printf "video:     %s frames, %s, %s (%s)\n" "$frames" "$size" "$codec" "$ffmpeg_codec"
printf "overlay:   motive export video  %.2f s = %.0f frames/s (%s frames written)\n" "$overlay_s" "$(echo "$frames / $overlay_s" | bc -l)" "$out_frames"
printf "reference: ffmpeg transcode     %.2f s = %.0f frames/s\n" "$ffmpeg_s" "$(echo "$frames / $ffmpeg_s" | bc -l)"
printf "ratio:     the overlay export costs %.2f x the plain transcode\n" "$(echo "$overlay_s / $ffmpeg_s" | bc -l)"
# CPU seconds of the one-demo runs (the least of each side's runs).
overlay_cpu=$(awk -v m="$motive" '$1 == m {print $2}' "$cpu_log" | head -"$runs" | best)
ffmpeg_cpu=$(awk '$1 == "ffmpeg" {print $2}' "$cpu_log" | head -"$runs" | best)
printf "cpu:       export %.2f s, transcode %.2f s of CPU: %.2f x\n" "$overlay_cpu" "$ffmpeg_cpu" "$(echo "$overlay_cpu / $ffmpeg_cpu" | bc -l)"
printf "start-up:  motive --version %.2f s, ffmpeg -version %.2f s; net of both: %.2f x\n" \
  "$startup_s" "$ffmpeg_startup_s" "$(echo "($overlay_s - $startup_s) / ($ffmpeg_s - $ffmpeg_startup_s)" | bc -l)"
printf "all:       %s demos, %s frames: export video --all %.2f s, ffmpeg %.2f s, ratio %.2f x\n" \
  "$(ls -d "$work"/kitchen/demos/*/ | wc -l)" "$all_frames" "$all_s" "$ffmpeg_all_s" "$(echo "$all_s / $ffmpeg_all_s" | bc -l)"

# The first demo again with a camera-like video: sensor noise on every frame
# (ffmpeg's noise filter, temporal and uniform, strength 8), coded at CRF 18
# so that the noise stays in it: about 5 Mbit/s, as a camera's recording.
noisy="$work/noisy"
if [ ! -f "$work/noisy.db" ]; then
  rm -rf "$noisy"
  mkdir -p "$noisy/demos"
  cp -r "$work/kitchen/demos/000001" "$noisy/demos/"
  for f in "$work"/kitchen/*; do [ "$(basename "$f")" = demos ] || cp -r "$f" "$noisy/"; done
  ffmpeg -nostdin -y -v error -i "$video" -vf noise=alls=8:allf=t+u -c:v libx264 -crf 18 -pix_fmt yuv420p \
    "$noisy/demos/000001/rgb.mp4"
  "$motive" import "$noisy" --db "$work/noisy.db" >/dev/null 2>&1
  "$motive" reason --all --db "$work/noisy.db" --set planner_iterations=300 >/dev/null 2>&1
fi
noisy_runs=() ffmpeg_noisy_runs=()
for i in $(seq "$runs"); do
  noisy_runs+=("$(time_of "$motive" export video 000001 --db "$work/noisy.db" -o "$work/noisy_overlay.mp4" --codec "$codec" --force)")
  ffmpeg_noisy_runs+=("$(time_of ffmpeg -nostdin -y -v error -i "$noisy/demos/000001/rgb.mp4" "${ffmpeg_args[@]}" -pix_fmt yuv420p "$work/transcode.mp4")")
done
noisy_s=$(printf '%s\n' "${noisy_runs[@]}" | best)
ffmpeg_noisy_s=$(printf '%s\n' "${ffmpeg_noisy_runs[@]}" | best)
printf "noisy:     the same demo, camera-like video: export video %.2f s, ffmpeg %.2f s, ratio %.2f x\n" \
  "$noisy_s" "$ffmpeg_noisy_s" "$(echo "$noisy_s / $ffmpeg_noisy_s" | bc -l)"

# The first demo again as an image sequence (rgb/000000.png ..., the BOP
# form), against ffmpeg encoding the same pictures.
sequence="$work/sequence"
if [ ! -f "$work/sequence.db" ]; then
  rm -rf "$sequence"
  mkdir -p "$sequence/demos/000001/rgb"
  for f in "$work"/kitchen/demos/000001/*; do
    [ "$(basename "$f")" = rgb.mp4 ] || cp -r "$f" "$sequence/demos/000001/"
  done
  for f in "$work"/kitchen/*; do [ "$(basename "$f")" = demos ] || cp -r "$f" "$sequence/"; done
  # The demo names no video: its frames are the pictures (perl is in every
  # Debian system).
  perl -0pi -e 's/,\s*"video"\s*:\s*"[^"]*"//; s/"video"\s*:\s*"[^"]*"\s*,?//' "$sequence/demos/000001/demo.json"
  ffmpeg -nostdin -v error -i "$video" -start_number 0 "$sequence/demos/000001/rgb/%06d.png"
  "$motive" import "$sequence" --db "$work/sequence.db" >/dev/null 2>&1
  "$motive" reason --all --db "$work/sequence.db" --set planner_iterations=300 >/dev/null 2>&1
fi
sequence_runs=() ffmpeg_sequence_runs=()
fps=$(ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate -of csv=p=0 "$video")
for i in $(seq "$runs"); do
  sequence_runs+=("$(time_of "$motive" export video 000001 --db "$work/sequence.db" -o "$work/sequence_overlay.mp4" --codec "$codec" --force)")
  ffmpeg_sequence_runs+=("$(time_of ffmpeg -nostdin -y -v error -framerate "$fps" -i "$sequence/demos/000001/rgb/%06d.png" "${ffmpeg_args[@]}" -pix_fmt yuv420p "$work/transcode.mp4")")
done
sequence_s=$(printf '%s\n' "${sequence_runs[@]}" | best)
ffmpeg_sequence_s=$(printf '%s\n' "${ffmpeg_sequence_runs[@]}" | best)
printf "pictures:  the same demo as PNG pictures: export video %.2f s, ffmpeg %.2f s, ratio %.2f x\n" \
  "$sequence_s" "$ffmpeg_sequence_s" "$(echo "$sequence_s / $ffmpeg_sequence_s" | bc -l)"
