#!/usr/bin/env bash
# Builds the Debian package of a configured and built build directory (cpack -G DEB) and checks
# it: the file list against the build's manifest, the control fields (Depends must name the
# Debian package of every shared library an executable links), the conffiles, the maintainer
# scripts, and every systemd unit with `systemd-analyze verify` on the unpacked tree. A unit
# broken on purpose must fail the same verification, so a verifier that checks nothing cannot
# pass. The ctest test `package_deb` (label package) runs it.
#
# Usage: deploy/package/check-package.sh BUILD_DIR
set -euo pipefail

BUILD_DIR="$(cd "${1:?usage: check-package.sh BUILD_DIR}" && pwd)"
OUT_DIR="$BUILD_DIR/package/check"
failures=0

say() { printf 'check-package: %s\n' "$*"; }
fail() { printf 'check-package: FAIL: %s\n' "$*" >&2; failures=$((failures + 1)); }
die() { printf 'check-package: ERROR: %s\n' "$*" >&2; exit 1; }

for tool in cpack dpkg-deb dpkg-shlibdeps dpkg-query systemd-analyze; do
  command -v "$tool" >/dev/null 2>&1 || die "'$tool' is needed (deploy/install-deps.sh installs it)"
done
manifest="$BUILD_DIR/package/manifest.txt"
[[ -f "$manifest" ]] || die "$manifest is missing: configure $BUILD_DIR first"
version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$BUILD_DIR/CPackConfig.cmake")"
[[ -n "$version" ]] || die "no CPACK_PACKAGE_VERSION in $BUILD_DIR/CPackConfig.cmake"

rm -rf "$OUT_DIR"
mkdir -p "$OUT_DIR"
say "cpack -G DEB (version $version)"
cpack --config "$BUILD_DIR/CPackConfig.cmake" -B "$OUT_DIR" >"$OUT_DIR/cpack.log" 2>&1 ||
  { cat "$OUT_DIR/cpack.log" >&2; die "cpack failed"; }
deb="$OUT_DIR/mwd_${version}_amd64.deb"
[[ -f "$deb" ]] || die "cpack made no $(basename "$deb"): $(ls "$OUT_DIR")"
say "$(basename "$deb"): $(stat -c %s "$deb") bytes"

# 1. The file list: exactly the manifest, every executable runnable.
dpkg-deb -c "$deb" | awk '$1 !~ /^d/ { sub(/^\./, "", $6); print $6 }' | sort >"$OUT_DIR/files.txt"
sort "$manifest" >"$OUT_DIR/expected-files.txt"
if ! diff -u "$OUT_DIR/expected-files.txt" "$OUT_DIR/files.txt" >"$OUT_DIR/files.diff"; then
  fail "the package's files differ from the manifest (- missing, + unexpected):"
  cat "$OUT_DIR/files.diff" >&2
fi
for must in /usr/bin/mwd-acquisition /usr/bin/mwd-solver /usr/bin/mwd-gateway /usr/bin/mwd-monitor \
            /usr/bin/mwd-pki /etc/mwd/gateway.yaml /etc/default/mwd \
            /usr/share/mwd/fastdds/mwd_single_host.xml /usr/share/mwd/can/mwd.dbc \
            /usr/lib/systemd/system/mwd-rig.target; do
  grep -qxF "$must" "$OUT_DIR/files.txt" || fail "$must is not in the package"
done
root="$OUT_DIR/root"
dpkg-deb -x "$deb" "$root"
is_elf() { [[ "$(head -c 4 "$1")" == $'\x7fELF' ]]; }
for exe in "$root"/usr/bin/*; do
  [[ -x "$exe" ]] || fail "${exe#"$root"} is not executable"
  is_elf "$exe" || continue # a script (mwd-pki): checked below
  if file_out="$(LC_ALL=C objdump -h "$exe" 2>/dev/null)" && grep -q '\.debug_info' <<<"$file_out"; then
    fail "${exe#"$root"} is not stripped"
  fi
  "$exe" --version >/dev/null 2>&1 || fail "${exe#"$root"} --version fails"
done
# mwd-pki: the script, with the package's version filled in.
pki_version="$(bash "$root/usr/bin/mwd-pki" --version 2>&1 || true)"
[[ "$pki_version" == "mwd-pki $version" ]] || fail "/usr/bin/mwd-pki --version says '$pki_version', not 'mwd-pki $version'"
bash -n "$root/usr/bin/mwd-pki" || fail "/usr/bin/mwd-pki is not valid bash"

# 2. Control fields. Depends is dpkg-shlibdeps' answer; check it against the packages that own
# the libraries the executables link directly (their NEEDED entries, resolved by ldd), found here
# independently with objdump and dpkg -S. A package may be named by a name it Provides.
dpkg-deb -I "$deb" >"$OUT_DIR/info.txt"
field() { dpkg-deb -f "$deb" "$1"; }
[[ "$(field Package)" == mwd ]] || fail "Package is '$(field Package)', not mwd"
[[ "$(field Version)" == "$version" ]] || fail "Version is '$(field Version)', not $version"
[[ "$(field Architecture)" == amd64 ]] || fail "Architecture is '$(field Architecture)', not amd64"
depends="$(field Depends)"
say "Depends: $depends"
depends_names=" $(tr ',' '\n' <<<"$depends" | sed 's/^ *//; s/[ (].*//' | tr '\n' ' ')"
for exe in "$root"/usr/bin/*; do
  is_elf "$exe" || continue
  LC_ALL=C objdump -p "$exe" | awk '$1 == "NEEDED" { print $2 }' >"$OUT_DIR/needed.txt"
  ldd "$exe" | awk 'NR == FNR { needed[$1] = 1; next } $2 == "=>" && ($1 in needed) { print $3 }' \
    "$OUT_DIR/needed.txt" -
done | sort -u >"$OUT_DIR/libraries.txt"
[[ -s "$OUT_DIR/libraries.txt" ]] || fail "no linked library found (objdump, ldd)"
while read -r lib; do
  owner="$(dpkg-query -S "$lib" 2>/dev/null || dpkg-query -S "$(readlink -f "$lib")" 2>/dev/null || true)"
  owner="${owner%%:*}"
  if [[ -z "$owner" ]]; then
    fail "$lib (linked by an executable) belongs to no Debian package"
    continue
  fi
  names=" $owner $(dpkg-query -W -f='${Provides}' "$owner" | tr ',' '\n' | sed 's/^ *//; s/[ (].*//' | tr '\n' ' ')"
  found=0
  for name in $names; do [[ "$depends_names" == *" $name "* ]] && found=1; done
  [[ $found -eq 1 ]] || fail "Depends lacks $owner (the package of $lib)"
done <"$OUT_DIR/libraries.txt"
for pkg in adduser libfastrtps2.9 libspdlog1.10-fmt9 libyaml-cpp0.7 libsqlite3-0; do
  [[ "$depends_names" == *" $pkg "* ]] || fail "Depends lacks $pkg"
done

# 3. Conffiles and maintainer scripts.
control="$OUT_DIR/control"
dpkg-deb -e "$deb" "$control"
grep '^/etc/' "$OUT_DIR/files.txt" >"$OUT_DIR/etc-files.txt" || true
if ! diff -u "$OUT_DIR/etc-files.txt" <(sort "$control/conffiles" 2>/dev/null) >"$OUT_DIR/conffiles.diff"; then
  fail "conffiles is not every file under /etc (- not a conffile, + not in the package):"
  cat "$OUT_DIR/conffiles.diff" >&2
fi
for script in postinst prerm postrm; do
  [[ -x "$control/$script" ]] || { fail "the package has no executable $script"; continue; }
  sh -n "$control/$script" || fail "$script is not valid sh"
done
grep -q 'adduser .*--system .*mwd$' "$control/postinst" || fail "postinst does not create the mwd system user"
grep -q 'install -d -m 0750 -o root -g mwd /etc/mwd/security' "$control/postinst" ||
  fail "postinst does not make /etc/mwd/security (0750, group mwd)"
[[ "$(field Recommends)" == *openssl* ]] || fail "Recommends lacks openssl (mwd-pki needs it)"
grep -qx 'MWD_BUS_ARGS=' "$root/etc/default/mwd" ||
  fail "/etc/default/mwd does not leave the rig unsecured by default (MWD_BUS_ARGS=)"

# 4. The systemd units.
unit_dir="$root/usr/lib/systemd/system"
services=(mwd-acquisition mwd-solver mwd-solver-standby mwd-gateway mwd-rig-depth mwd-can-bridge mwd-record mwd-dashboard)
key_of() { sed -n "s/^$2=//p" "$1"; } # key_of UNIT KEY: its values, one a line
for name in "${services[@]}"; do
  unit="$unit_dir/$name.service"
  [[ -f "$unit" ]] || { fail "no unit $name.service"; continue; }
  [[ "$(key_of "$unit" Restart)" == on-failure ]] || fail "$name: Restart is not on-failure"
  [[ "$(key_of "$unit" User)" == mwd ]] || fail "$name: User is not mwd"
  [[ " $(key_of "$unit" StateDirectory) " == *" mwd "* ]] || fail "$name: StateDirectory lacks mwd"
  [[ "$(key_of "$unit" StandardError)" == journal ]] || fail "$name: StandardError is not the journal"
  grep -qx 'WantedBy=mwd-rig.target' "$unit" || fail "$name: not WantedBy mwd-rig.target"
  [[ "$(key_of "$unit" EnvironmentFile)" == -/etc/default/mwd ]] ||
    fail "$name: EnvironmentFile is not -/etc/default/mwd"
  [[ "$(key_of "$unit" ExecStart)" == *' $MWD_BUS_ARGS' ]] ||
    fail "$name: ExecStart does not end with \$MWD_BUS_ARGS (the security switch)"
  exec_path="$(key_of "$unit" ExecStart | awk '{ print $1 }')"
  grep -qxF "$exec_path" "$OUT_DIR/files.txt" || fail "$name: ExecStart runs $exec_path, which the package lacks"
  for conf in $(key_of "$unit" ExecStart | grep -o '/etc/mwd/[^ ]*' || true); do
    grep -qxF "$conf" "$OUT_DIR/files.txt" || fail "$name: ExecStart reads $conf, which the package lacks"
  done
done
[[ "$(key_of "$unit_dir/mwd-gateway.service" SupplementaryGroups)" == dialout ]] ||
  fail "mwd-gateway: the serial line's group dialout is not granted"
for name in mwd-acquisition mwd-solver mwd-gateway mwd-rig-depth mwd-dashboard; do
  grep -q "^Wants=.*$name.service" "$unit_dir/mwd-rig.target" || fail "mwd-rig.target does not want $name"
done
# The standby joins the rig only when enabled: it needs exclusive ownership on every participant.
! grep -q "^Wants=.*mwd-solver-standby.service" "$unit_dir/mwd-rig.target" ||
  fail "mwd-rig.target wants mwd-solver-standby: a rig without exclusive ownership would get two solvers"

# systemd-analyze verify, offline, on the unpacked tree (--root: the ExecStart binaries are found
# there), with the host's own units beside ours (sysinit.target, network.target, ...). Any message
# fails a unit, not only the exit status: a misspelt key is only a warning to systemd.
host_units=/usr/lib/systemd/system
[[ -f "$host_units/sysinit.target" ]] || die "$host_units/sysinit.target is missing (install systemd)"
cp -an "$host_units/." "$unit_dir/"
verify() { # verify UNIT-FILE: prints systemd-analyze's messages, fails on any
  local out status
  set +e
  out="$(SYSTEMD_LOG_COLOR=0 systemd-analyze verify --root="$root" --man=no "$1" 2>&1)"
  status=$?
  set -e
  out="$(grep -v "^$" <<<"$out" || true)"
  printf '%s' "$out"
  [[ $status -eq 0 && -z "$out" ]]
}
units=("$unit_dir"/mwd-*.service "$unit_dir"/mwd-rig.target)
for unit in "${units[@]}"; do
  if msg="$(verify "$unit")"; then
    say "systemd-analyze verify ${unit#"$root"}: clean"
  else
    fail "systemd-analyze verify ${unit#"$root"}: $msg"
  fi
done
# The same verification must reject a broken unit: a misspelt value, a misspelt key, and a
# missing executable.
broken="$unit_dir/mwd-broken-on-purpose.service"
sed 's/^Restart=on-failure/Restart=on-falure/' "$unit_dir/mwd-solver.service" >"$broken"
if msg="$(verify "$broken")"; then
  fail "systemd-analyze verify passed a unit with Restart=on-falure: it verifies nothing here"
else
  say "a unit with Restart=on-falure is rejected: $(head -n1 <<<"$msg")"
fi
sed 's/^User=mwd/Usr=mwd/' "$unit_dir/mwd-solver.service" >"$broken"
if msg="$(verify "$broken")"; then
  fail "systemd-analyze verify passed a unit with the key Usr="
else
  say "a unit with the key Usr= is rejected: $(head -n1 <<<"$msg")"
fi
sed 's|^ExecStart=/usr/bin/mwd-solver|ExecStart=/usr/bin/mwd-no-such-solver|' \
  "$unit_dir/mwd-solver.service" >"$broken"
if msg="$(verify "$broken")"; then
  fail "systemd-analyze verify passed a unit whose executable does not exist"
else
  say "a unit whose executable does not exist is rejected: $(head -n1 <<<"$msg")"
fi
rm -f "$broken"

if [[ $failures -gt 0 ]]; then
  say "$failures check(s) FAILED"
  exit 1
fi
say "all checks passed: $(wc -l <"$OUT_DIR/files.txt") files, $(wc -l <"$OUT_DIR/libraries.txt") linked libraries covered by Depends"
