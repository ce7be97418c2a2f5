#!/usr/bin/env bash
# Issue 8's packaging check: builds the .deb from a build directory with CPack, checks its
# metadata (dependencies derived by dpkg-shlibdeps), runs lintian on it (no errors, no
# warnings), unpacks it into a scratch root, validates
# the desktop entry and AppStream metadata there, and runs the installed rotafold-cli on an
# installed example.
#   tests/packaging/deb_package_test.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

(cd "$scratch" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/out" >cpack.log 2>&1) ||
  { cat "$scratch/cpack.log" >&2; fail "cpack -G DEB did not build the package"; }
debs=("$scratch"/out/rotafold_*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || fail "expected one rotafold_*.deb, got: ${debs[*]}"
deb=${debs[0]}
echo "package: $(basename "$deb") ($(du -h "$deb" | cut -f1))"

# Metadata: the dependencies come from the binaries' libraries, with the versions shlibdeps sets.
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for library in 'libc6 (>= ' 'libqt6widgets6' 'libqt6core6' 'libnlopt' 'libvtk9' 'libstdc++6 (>= '; do
  [[ $depends == *"$library"* ]] || fail "Depends lacks $library"
done
[ "$(dpkg-deb -f "$deb" Package)" = rotafold ] || fail "the package is not called rotafold"
[ "$(dpkg-deb -f "$deb" Section)" = graphics ] || fail "the package's section is not graphics"

root="$scratch/root"
dpkg-deb -x "$deb" "$root"
for file in usr/bin/rotafold usr/bin/rotafold-cli \
  usr/share/applications/org.rotafold.Rotafold.desktop \
  usr/share/metainfo/org.rotafold.Rotafold.metainfo.xml \
  usr/share/mime/packages/org.rotafold.Rotafold.xml \
  usr/share/icons/hicolor/scalable/apps/org.rotafold.Rotafold.svg \
  usr/share/rotafold/examples/origami-sphere-6.rfold \
  usr/share/rotafold/examples/lamp-shade-5.rfold \
  usr/share/rotafold/examples/bowl-8.rfold \
  usr/share/doc/rotafold/user-guide/README.md \
  usr/share/doc/rotafold/images/workbench.png; do
  [ -s "$root/$file" ] || fail "the package does not install /$file"
done
for size in 16 24 32 48 64 128 256 512; do
  png="$root/usr/share/icons/hicolor/${size}x${size}/apps/org.rotafold.Rotafold.png"
  [ -s "$png" ] || fail "no ${size}x${size} icon"
  # The PNG header's width and height (bytes 16-23, big-endian).
  read -r w h < <(od -An -tu1 -j16 -N8 "$png" |
    awk '{print $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}')
  [ "$w" = "$size" ] && [ "$h" = "$size" ] || fail "the ${size}x${size} icon is ${w}x${h}"
done
# Every relative link of the installed guide (chapters, pictures, developer pages) resolves.
for page in "$root"/usr/share/doc/rotafold/user-guide/*.md; do
  { grep -oE '\]\([^)#]*' "$page" || true; } | sed 's/^](//' | { grep -v -e '^[a-z]*:' -e '^$' || true; } | sort -u |
    while read -r target; do
      [ -e "$(dirname "$page")/$target" ] || fail "$(basename "$page") links to $target, not installed"
    done
done
file "$root/usr/bin/rotafold-cli" | grep -q 'stripped' || fail "rotafold-cli: not an executable"
file "$root/usr/bin/rotafold-cli" | grep -q 'not stripped' && fail "rotafold-cli is not stripped"

# Debian's own checker: no errors and no warnings (informational tags are listed, not failed).
lintian_log="$scratch/lintian.log"
status=0
lintian --fail-on error,warning --tag-display-limit 0 --display-info --pedantic "$deb" >"$lintian_log" 2>&1 || status=$?
cat "$lintian_log"
[ "$status" -eq 0 ] || fail "lintian reports errors or warnings on $(basename "$deb") (exit $status)"

# The manual pages, made from the option tables at build time, render without a warning.
for page in rotafold rotafold-cli; do
  manual="$root/usr/share/man/man1/$page.1.gz"
  [ -s "$manual" ] || fail "the package does not install the manual page $page(1)"
  warnings=$(MANWIDTH=80 LC_ALL=C.UTF-8 man --warnings -E UTF-8 -l "$manual" 2>&1 >/dev/null)
  [ -z "$warnings" ] || fail "$page(1) renders with warnings: $warnings"
  MANWIDTH=80 man -l "$manual" 2>/dev/null | grep -q -- '--version' || fail "$page(1) lists no --version"
done
for file in usr/share/doc/rotafold/copyright usr/share/doc/rotafold/changelog.gz; do
  [ -s "$root/$file" ] || fail "the package does not install /$file"
done

desktop-file-validate "$root/usr/share/applications/org.rotafold.Rotafold.desktop" ||
  fail "desktop-file-validate rejects the desktop entry"
appstreamcli validate --no-net "$root/usr/share/metainfo/org.rotafold.Rotafold.metainfo.xml" ||
  fail "appstreamcli rejects the metainfo"

# The installed programs run from the scratch root (all our own code is linked in statically).
info=$("$root/usr/bin/rotafold-cli" info "$root/usr/share/rotafold/examples/origami-sphere-6.rfold") ||
  fail "the installed rotafold-cli info failed"
echo "$info"
grep -q 'N = 6' <<<"$info" || fail "rotafold-cli info does not report the sphere's 6 segments"
"$root/usr/bin/rotafold-cli" --version | grep -q "$(dpkg-deb -f "$deb" Version)" ||
  fail "rotafold-cli --version does not match the package version"
"$root/usr/bin/rotafold" --version >/dev/null || fail "the installed rotafold --version failed"
echo "OK"
