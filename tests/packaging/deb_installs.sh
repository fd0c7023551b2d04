#!/usr/bin/env bash
# The .deb as a user gets it: made by CPack from this build, unpacked into a scratch root
# (dpkg -x, no root needed), then the unpacked sorter-cli and sorter run from there and find
# their resources in <root>/usr/share/sorter. Usage: deb_installs.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB --config CPackConfig.cmake -B "$work/out") >"$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log" >&2; fail "cpack did not make the package"; }
deb=$(ls "$work"/out/*.deb 2>/dev/null | head -n 1)
[ -n "$deb" ] || fail "no .deb in $work/out"
echo "package: $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB)"

# Its dependencies were computed from the binaries.
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libqt6core6 libqt6widgets6 libopencv-core libqt6sql6-sqlite qt6-qpa-plugins; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib"
done

root="$work/root"
dpkg -x "$deb" "$root"
for f in usr/bin/sorter usr/bin/sorter-cli usr/share/applications/sorter.desktop \
  usr/share/sorter/profiles usr/share/sorter/grades usr/share/sorter/cell/default.yaml; do
  [ -e "$root/$f" ] || fail "the package lacks /$f"
done

# The unpacked command line works on its own.
"$root/usr/bin/sorter-cli" --version | grep -q "sorter-cli" || fail "sorter-cli --version"
out=$("$root/usr/bin/sorter-cli" run-sim --fruits 6 --seed 3 --json) || fail "run-sim: $out"
grep -Eq '"sorting": ?1[,}]' <<<"$out" || fail "run-sim did not sort every fruit: $out"

# The unpacked window starts, shows the shipped profiles from <root>/usr/share/sorter, and saves
# a screenshot.
export QT_QPA_PLATFORM=offscreen HOME="$work/home" XDG_RUNTIME_DIR="$work/run"
mkdir -p "$HOME" "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
"$root/usr/bin/sorter" --no-settings --no-records --screenshot "$work/shot.png" --after-ms 1500 \
  >"$work/sorter.log" 2>&1 || { cat "$work/sorter.log" >&2; fail "sorter --screenshot"; }
[ -s "$work/shot.png" ] || fail "no screenshot written"
# (said in its log file, in the data folder under $HOME)
grep -rqs "profile(s) from $root/usr/share/sorter/profiles" "$HOME" ||
  { cat "$work/sorter.log" >&2; grep -rh "profile" "$HOME" >&2 || true
    fail "the window did not take the installed profiles"; }
echo "ok: unpacked into a scratch root, sorter-cli sorted, sorter saved $(du -k "$work/shot.png" | cut -f1) KiB"
