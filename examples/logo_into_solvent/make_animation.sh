#!/bin/sh
# Makes the README animation and still of the logo falling into solvent from the example's side-view frames, and
# copies its lit paper view. Needs ffmpeg and pngquant (Debian packages); nothing in the build or the tests uses them.
#
#   examples/logo_into_solvent/make_animation.sh [frames folder] [docs/images] [still frame]
#   (frames folder: where logo_into_solvent wrote side_NNNN.png; default out/logo_into_solvent;
#    still frame: the side view used for the still, default the last; the paper image is always the end's:
#    paper_lit.png when the run wrote it, else the last paper_NNNN.png)
# docs/images/logo_into_solvent.{gif,png} and logo_paper_lit.png were made from the default run with still frame 21
# (t = 0.7 s, the last letter just landed) above the lit paper at the end (t = 1.2 s).
set -eu
src=${1:-out/logo_into_solvent}
dst=${2:-docs/images}
still=${3:-}
mkdir -p "$dst"
# Animated GIF: every frame at 15 fps (half speed of the 30 fps simulation), pixels doubled, 96-colour palette.
ffmpeg -loglevel error -y -framerate 15 -i "$src/side_%04d.png" \
  -vf "scale=iw*2:ih*2:flags=neighbor,split[a][b];[a]palettegen=max_colors=96:stats_mode=full[p];[b][p]paletteuse=dither=bayer:bayer_scale=3" \
  -loop 0 "$dst/logo_into_solvent.gif"
# Still: a side view above the paper seen from above at the end.
if [ -n "$still" ]; then last=$(printf '%s/side_%04d.png' "$src" "$still"); else last=$(ls "$src"/side_*.png | tail -n 1); fi
if [ -f "$src/paper_lit.png" ]; then paper="$src/paper_lit.png" scaling=lanczos; else paper=$(ls "$src"/paper_*.png | tail -n 1) scaling=neighbor; fi
w=$(ffprobe -v error -select_streams v -show_entries stream=width -of csv=p=0 "$last")
ffmpeg -loglevel error -y -i "$last" -i "$paper" \
  -filter_complex "[0]scale=iw*2:ih*2:flags=neighbor[s];[1]scale=$((2 * w)):-2:flags=$scaling[p];[s][p]vstack" \
  -frames:v 1 "$dst/logo_into_solvent.png"
# The lit paper at its own 1024 pixels; it and the still quantised to 128 colours for size (the grain compresses poorly).
if [ -f "$src/paper_lit.png" ]; then
  pngquant --force --speed 1 128 --ext .png "$dst/logo_into_solvent.png"
  pngquant --force --speed 1 128 --output "$dst/logo_paper_lit.png" "$src/paper_lit.png"
  ls -l "$dst/logo_paper_lit.png"
fi
ls -l "$dst/logo_into_solvent.gif" "$dst/logo_into_solvent.png"
