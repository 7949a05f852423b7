#!/usr/bin/env bash
# operator.package_install: the Debian package of a build folder. Runs CPack there (into
# BUILD/package-test) and checks the package with dpkg-deb: its file name, Depends (from
# dpkg-shlibdeps and the extra ones), the conffile, the files it installs. As root it then
# installs it with apt-get, runs the installed npr-wall on the installed config from a scratch
# folder with nothing of the build tree in reach (env -i), checks the tiles' last frames and
# wall.png it wrote, and purges the package again (also after a failure). It refuses to touch
# a machine that already has the package, its config, its state folder or its user.
# Without root only the package checks run (the installed config's journal is an absolute
# path, /var/lib/npr-wall/journal, so the wall cannot run from an unpacked copy).
# Usage: install_test.sh BUILD_DIR
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: $0 BUILD_DIR" >&2; exit 2; }
build=$(cd "$1" && pwd)
config=$build/CPackConfig.cmake
[ -f "$config" ] || { echo "FAIL: no $config (cmake/Packaging.cmake not included?)"; exit 1; }

fail() {
  echo "FAIL: $*"
  exit 1
}
check() { echo "check: $*"; }

pkgdir=$build/package-test
tmp=""
installed_by_test=0
status_of() { dpkg-query -W -f='${Status}' npr-wall 2>/dev/null || true; }
cleanup() {
  local rc=$?
  set +e
  if [ "$installed_by_test" = 1 ]; then
    if [ -n "$(status_of)" ] && ! status_of | grep -q ' not-installed$'; then
      echo "cleanup: purging npr-wall"
      DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq npr-wall >/dev/null 2>&1 ||
        dpkg --purge npr-wall >/dev/null 2>&1
    fi
    rm -rf /var/lib/npr-wall
  fi
  [ -n "$tmp" ] && rm -rf "$tmp"
  if [ "$rc" -eq 0 ]; then
    rm -rf "$pkgdir"
  else
    echo "the package and CPack's scratch folder are kept in $pkgdir"
  fi
  exit "$rc"
}
trap cleanup EXIT

# (a) CPack, into a folder of its own.
version=$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\([^"]*\)")$/\1/p' "$config")
[ -n "$version" ] || fail "no CPACK_PACKAGE_VERSION in $config"
arch=$(dpkg --print-architecture)
rm -rf "$pkgdir"
mkdir -p "$pkgdir"
echo "cpack: $config into $pkgdir"
if ! cpack --config "$config" -B "$pkgdir" >"$pkgdir/cpack.log" 2>&1; then
  cat "$pkgdir/cpack.log"
  fail "cpack failed"
fi

# (b) The package, as dpkg-deb sees it.
name=npr-wall_${version}_${arch}.deb
check "the package's file name is $name"
debs=$(find "$pkgdir" -maxdepth 1 -name "*.deb" -printf "%f\n")
[ "$debs" = "$name" ] || fail "cpack wrote '$debs', not $name"
deb=$pkgdir/$name

field() { dpkg-deb -f "$deb" "$1"; }
check "Package: npr-wall, Version: $version, Architecture: $arch"
[ "$(field Package)" = npr-wall ] || fail "Package is '$(field Package)'"
[ "$(field Version)" = "$version" ] || fail "Version is '$(field Version)'"
[ "$(field Architecture)" = "$arch" ] || fail "Architecture is '$(field Architecture)'"
depends=$(field Depends)
echo "Depends: $depends"
echo "Recommends: $(field Recommends)"
# A package name in a Depends list: at the start or after ", " or "| ", then a version, a
# comma, an alternative or the end.
lists() { echo "$1" | grep -Eq "(^|[,|] *)$2( *[(,|]|$)"; }
for p in libzmq5 libglfw3 fonts-dejavu-core libegl-mesa0 libgl1-mesa-dri adduser; do
  check "Depends lists $p"
  lists "$depends" "$p" || fail "Depends does not list $p"
done
check "iproute2 is recommended"
lists "$(field Recommends)" iproute2 || fail "Recommends does not list iproute2"

check "conffiles lists /etc/npr-wall/wall.json"
conffiles=$(dpkg-deb -I "$deb" conffiles 2>/dev/null) || fail "the package has no conffiles"
echo "$conffiles" | grep -qx /etc/npr-wall/wall.json || fail "conffiles is: $conffiles"
for script in postinst prerm postrm; do
  check "the package has a $script"
  dpkg-deb -I "$deb" "$script" >/dev/null 2>&1 || fail "no $script in the package"
done

# (member names as ./usr/bin/... or usr/bin/...)
contents=$(dpkg-deb --fsys-tarfile "$deb" | tar -t | sed 's|^\./||')
for f in usr/bin/npr-wall usr/bin/npr-master usr/bin/npr-render-node usr/bin/npr-calibrate \
  usr/bin/npr-input usr/share/npr-wall/web/index.html usr/share/npr-wall/configs/small-2x2.json \
  etc/npr-wall/wall.json lib/systemd/system/npr-wall.service \
  lib/systemd/system/npr-master.service lib/systemd/user/npr-render-node@.service \
  usr/share/doc/npr-wall/README.md; do
  check "the package installs /$f"
  echo "$contents" | grep -qxF "$f" || fail "/$f is not in the package"
done
check "the installed config keeps its state in /var/lib/npr-wall"
walljson=$(dpkg-deb --fsys-tarfile "$deb" | tar -xO --wildcards '*etc/npr-wall/wall.json')
echo "$walljson" | grep -q '"dir": "/var/lib/npr-wall/journal"' ||
  fail "etc/npr-wall/wall.json has no wall.journal.dir /var/lib/npr-wall/journal"

# (c) Installed, as root.
if [ "$(id -u)" -ne 0 ]; then
  echo "not root: the package is not installed and the installed wall is not run (its config's"
  echo "wall.journal.dir is the absolute /var/lib/npr-wall/journal, so the programs cannot run"
  echo "from an unpacked copy); the package checks passed"
  exit 0
fi

# Nothing of someone's own wall may be replaced or purged by this test.
status=$(status_of)
if [ -n "$status" ] && ! echo "$status" | grep -q ' not-installed$'; then
  echo "FAIL: npr-wall is already on this machine ($status): this test would purge it."
  echo "Remove it yourself (sudo apt-get purge npr-wall) to run the install test here."
  exit 1
fi
for f in /etc/npr-wall/wall.json /var/lib/npr-wall; do
  if [ -e "$f" ]; then
    echo "FAIL: $f exists (a wall installed by hand?): installing and purging would replace it."
    exit 1
  fi
done
if getent passwd npr >/dev/null; then
  echo "FAIL: the user npr exists: purging the package would remove it."
  exit 1
fi

echo "install: apt-get install ./$name"
installed_by_test=1
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$deb" \
  >"$pkgdir/apt-install.log" 2>&1 || { cat "$pkgdir/apt-install.log"; fail "apt-get install failed"; }
check "npr-wall $version is installed"
[ "$(dpkg-query -W -f='${Status} ${Version}' npr-wall)" = "install ok installed $version" ] ||
  fail "dpkg says: $(status_of)"
check "dpkg knows /etc/npr-wall/wall.json as a conffile"
dpkg-query -W -f='${Conffiles}\n' npr-wall | grep -q '^ /etc/npr-wall/wall.json ' ||
  fail "not a conffile: $(dpkg-query -W -f='${Conffiles}' npr-wall)"
check "the postinst made the user npr and /var/lib/npr-wall owned by it"
getent passwd npr >/dev/null || fail "no user npr"
[ "$(stat -c %U:%G /var/lib/npr-wall)" = npr:npr ] ||
  fail "/var/lib/npr-wall is $(stat -c %U:%G /var/lib/npr-wall 2>&1)"
check "the operator page is installed"
[ -s /usr/share/npr-wall/web/index.html ] || fail "no /usr/share/npr-wall/web/index.html"

tmp=$(mktemp -d)
cd "$tmp"
env=(PATH=/usr/bin:/bin "HOME=$tmp")
# The sanitizers' settings of a sanitized build (ctest's ENVIRONMENT) and llvmpipe's threads.
for v in ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS LP_NUM_THREADS; do
  if [ -n "${!v:-}" ]; then env+=("$v=${!v}"); fi
done
echo "run: /usr/bin/npr-wall --config /etc/npr-wall/wall.json --headless --frames 90 --out $tmp/out"
echo "     in $tmp, with only ${env[*]}"
rc=0
timeout --kill-after=10 300 env -i "${env[@]}" /usr/bin/npr-wall --config /etc/npr-wall/wall.json \
  --headless --frames 90 --out "$tmp/out" >"$tmp/wall.log" 2>&1 || rc=$?
if [ "$rc" -ne 0 ]; then
  cat "$tmp/wall.log"
  fail "the installed npr-wall exited with $rc"
fi
tiles=$(grep -o '"id": *[0-9]*' /etc/npr-wall/wall.json | grep -o '[0-9]*$')
for t in $tiles; do
  check "it wrote tile $t's last frame, out/tile-$t.png"
  [ -s "$tmp/out/tile-$t.png" ] || { cat "$tmp/wall.log"; fail "no $tmp/out/tile-$t.png"; }
done
check "it wrote out/wall.png and out/master-stats.json"
[ -s "$tmp/out/wall.png" ] || { cat "$tmp/wall.log"; fail "no $tmp/out/wall.png"; }
[ -s "$tmp/out/master-stats.json" ] || { cat "$tmp/wall.log"; fail "no $tmp/out/master-stats.json"; }
check "the master served its status page from the installed files, its token in /var/lib/npr-wall"
grep -q "status page: open http://127.0.0.1:8470/#token=" "$tmp/wall.log" || { cat "$tmp/wall.log"; fail "no status page in the log"; }
grep -q "status page's files are not in" "$tmp/wall.log" && fail "the installed page was not found"
[ -s /var/lib/npr-wall/operator.token ] || fail "no /var/lib/npr-wall/operator.token"
[ "$(stat -c %a /var/lib/npr-wall/operator.token)" = 600 ] || fail "the token is readable by others"
check "the master kept its journal in /var/lib/npr-wall/journal"
[ -d /var/lib/npr-wall/journal ] || fail "no /var/lib/npr-wall/journal"

echo "purge: apt-get purge npr-wall"
cd /
DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq npr-wall >"$pkgdir/apt-purge.log" 2>&1 ||
  { cat "$pkgdir/apt-purge.log"; fail "apt-get purge failed"; }
check "the purge removed the package, its conffile, /var/lib/npr-wall and the user npr"
status=$(status_of)
[ -z "$status" ] || echo "$status" | grep -q ' not-installed$' || fail "after the purge dpkg says: $status"
[ ! -e /etc/npr-wall/wall.json ] || fail "/etc/npr-wall/wall.json is still there"
[ ! -e /var/lib/npr-wall ] || fail "/var/lib/npr-wall is still there"
! getent passwd npr >/dev/null || fail "the user npr is still there"
rm -rf /var/lib/npr-wall
echo "the package installs, runs the wall and purges cleanly"
