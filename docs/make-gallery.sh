#!/bin/sh
# make-gallery.sh: the beauty pass of every bundled scene, rendered by
# POV-Ray into docs/gallery/NAME.png, and docs/gallery/README.md listing
# each picture with the scene's own description (its leading comment).
# Run from the repository root (make docs does): RAYLAB names the CLI.
#   GALLERY_SIZE=WxH  picture size (default 320x240)
set -eu
RAYLAB=${RAYLAB:-build/raylab}
size=${GALLERY_SIZE:-320x240}
w=${size%x*}
h=${size#*x}
out=docs/gallery

command -v povray >/dev/null 2>&1 || { echo "make-gallery: povray is not on PATH" >&2; exit 1; }
[ -x "$RAYLAB" ] || { echo "make-gallery: no raylab CLI at $RAYLAB" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT INT TERM
mkdir -p "$out"

readme="$tmp/README.md"
cat >"$readme" <<'HEAD'
# Gallery

The beauty pass of every scene in `scenes/`, written by `raylab povgen
SCENE --pass beauty` and rendered by POV-Ray 3.7; `make docs` rebuilds
this page (`docs/make-gallery.sh`).  Each picture shows the scene's
surfaces with their materials and lights, seen by the scene's observer
(or, without one, from above and in front of the scene's extent); the
scene's probe rays are drawn in yellow from their start to their first
hit as the solver computes it, and the checkered sky shows what glass
bends.  Polylines are thin cylinders, point sets small spheres.  The
picture uses POV-Ray's default accuracy 1e-3 for numeric surfaces; the
data passes use the scene's tolerance (docs/povgen.md).

HEAD

for scene in scenes/*.rl; do
  name=$(basename "$scene" .rl)
  "$RAYLAB" povgen "$scene" --pass beauty --size "${w}x${h}" -o "$tmp/$name.pov"
  start=$(date +%s)
  if ! (cd "$tmp" && HOME="$tmp" povray -D -GA +A0.3 +W"$w" +H"$h" +I"$name.pov" +O"$name.png") \
      >"$tmp/$name.log" 2>&1; then
    cat "$tmp/$name.log" >&2
    echo "make-gallery: POV-Ray failed on $scene" >&2
    exit 1
  fi
  mv "$tmp/$name.png" "$out/$name.png"
  echo "gallery: $out/$name.png ($(( $(date +%s) - start )) s)"
  {
    echo "## $name"
    echo
    echo "![$name]($name.png)"
    echo
    echo "From \`$scene\`:"
    echo
    # the scene's leading comment block, as prose
    sed -n '/^#/!q; s/^# \{0,1\}//p' "$scene"
    echo
  } >>"$readme"
done
mv "$readme" "$out/README.md"
