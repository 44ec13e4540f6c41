# Helpers for the scripts that build and use a Debian chroot (.ci/fresh-machine-check.sh,
# deploy/package/chroot-check.sh). Sourced; the caller sets chroot_dir and defines warn.

# Mounts inside the chroot, undone in reverse order by chroot_unmount_all.
MOUNTS=()
mount_into() { # mount_into TARGET-INSIDE-CHROOT mount-arguments...
  local target="$chroot_dir$1"
  shift
  mkdir -p "$target"
  mount "$@" "$target"
  MOUNTS+=("$target")
}
chroot_unmount_all() {
  local i
  for ((i = ${#MOUNTS[@]} - 1; i >= 0; i--)); do
    umount "${MOUNTS[i]}" 2>/dev/null || umount -l "${MOUNTS[i]}" ||
      warn "could not unmount ${MOUNTS[i]}"
  done
  MOUNTS=()
}
# chroot_mount_api: /proc, /dev, /dev/pts and /dev/shm (Fast DDS's shared memory) of the host.
chroot_mount_api() {
  mount_into /proc -t proc proc
  mount_into /dev --bind /dev
  mount_into /dev/pts --bind /dev/pts
  mount_into /dev/shm --bind /dev/shm
}

# host_mirror: the first Debian bookworm archive of the host's apt sources, if any.
host_mirror() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [[ -f "$f" ]] || continue
    awk 'BEGIN { RS = ""; FS = "\n" }
         /(^|\n)Suites:[^\n]*[ \t]bookworm([ \t]|$|\n)/ && !/security/ {
           for (i = 1; i <= NF; i++) if ($i ~ /^URIs:/) { split($i, a, /[ \t]+/); print a[2]; exit }
         }' "$f"
  done | head -n1
  if [[ -f /etc/apt/sources.list ]]; then
    awk '$1 == "deb" && $3 == "bookworm" { print $2; exit }' /etc/apt/sources.list
  fi
}

# host_apt_sources DEST: copy the host's enabled Debian apt sources, so that the chroot sees the
# same archive (with its updates and security suites) as a fresh machine here would.
host_apt_sources() {
  local dest="$1" f copied=0
  for f in /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list; do
    [[ -f "$f" ]] || continue
    grep -qE 'debian(-security)?/?([[:space:]]|$)' "$f" || continue
    cp "$f" "$dest/etc/apt/sources.list.d/"
    copied=1
  done
  if [[ -f /etc/apt/sources.list ]] && grep -qE '^[[:space:]]*deb[[:space:]]' /etc/apt/sources.list; then
    cp /etc/apt/sources.list "$dest/etc/apt/sources.list"
  elif [[ $copied -eq 1 ]]; then
    : >"$dest/etc/apt/sources.list" # debootstrap's one-line list would duplicate the .sources
  fi
}

# chroot_stale_mounts: what is still mounted under chroot_dir (another run, or a killed one).
chroot_stale_mounts() {
  findmnt -rn -o TARGET | awk -v d="$chroot_dir" 'index($0, d "/") == 1' || true
}
