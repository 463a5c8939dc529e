#!/usr/bin/env bash
# The installed tools and Python package, with the source tree out of reach: a prefix made by
# cmake --install and then moved, and the .deb made by cpack, unpacked. Each runs the paper
# example from a folder of its own and finds its data under its own prefix.
# Arguments: the build folder, the source folder. It works in a fresh folder of its own outside
# the source tree (which it hides), removed at the end.
set -euo pipefail
build=$(realpath "$1") src=$(realpath "$2")
work=$(mktemp -d /tmp/nr_install_test.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/elsewhere"
cmake --install "$build" --prefix "$work/p1" > "$work/install.log"
mv "$work/p1" "$work/p2"
for f in bin/simulate-and-verify bin/regrasp-bench share/needle-regrasp/scenes/dual_psm_needle.xml \
         share/needle-regrasp/scenes/problems/paper_example.json share/needle-regrasp/models/psm.xml \
         lib/python3/dist-packages/needle_regrasp/__init__.py; do
  [ -e "$work/p2/$f" ] || { echo "not installed under the prefix: $f"; exit 1; }
done
(cd "$build" && cpack -G DEB -B "$work/deb" > "$work/cpack.log")
deb=$(ls "$work"/deb/needle-regrasp_*_amd64.deb)
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for p in libmujoco2.2.2 libompl16 python3-numpy ffmpeg; do
  case "$depends" in *"$p"*) ;; *) echo "the package's Depends lack $p"; exit 1 ;; esac
done
dpkg-deb -x "$deb" "$work/root"

# Each install, run from elsewhere; where user namespaces allow, with the source tree hidden
# under an empty tmpfs, so that a fallback to it would fail.
hide=""
if unshare -rm true 2> /dev/null; then hide="mount -t tmpfs tmpfs '$src' &&"; fi
for prefix in "$work/p2" "$work/root/usr"; do
  help=$(PATH="$prefix/bin:$PATH" simulate-and-verify --help)
  case "$help" in *"Shipped scenes and problems: $prefix/share/needle-regrasp"*) ;;
    *) echo "$prefix/bin/simulate-and-verify does not find its own data:"; echo "$help" | tail -2; exit 1 ;;
  esac
  # By its name on PATH, as users start an installed tool.
  run="cd '$work/elsewhere' && PATH='$prefix/bin':\$PATH simulate-and-verify --no-render --out out"
  py="PYTHONPATH='$prefix/lib/python3/dist-packages' /usr/bin/python3 -c 'import needle_regrasp as nr; \
d = nr._core._data_dir(); assert d == \"$prefix/share/needle-regrasp\", d; \
p = nr.Problem.load(d + \"/scenes/problems/paper_example.json\"); print(\"python:\", p.kind)'"
  if [ -n "$hide" ]; then
    unshare -rm sh -c "$hide $run && $py"
  else
    sh -c "$run && $py"
  fi
  echo "ran from $prefix"
done
