#!/usr/bin/env bash
# Runs a command with a vcan0..vcan3 interface available, inside a small VM, for machines whose kernel
# has no CAN (docs/architecture.md, "Tests over vcan", says why and what it costs).
#
#   scripts/vcan-vm.sh BUILD_DIR COMMAND [ARG...]
#
# The VM boots Debian's own kernel (the package linux-image-amd64 depends on, fetched with
# `apt-get download` and unpacked, never installed) under qemu TCG with an initramfs of busybox and
# the CAN, virtio and 9p modules. It sees the host's / read-only through virtio-9p with a tmpfs
# overlay on top, and BUILD_DIR read-write at the same path, so the host's own binaries run unchanged
# and results come back. COMMAND runs in BUILD_DIR as root in a chroot of that tree.
#
# Exit status: COMMAND's own, or
#   77  the VM cannot be prepared here (reason printed: no qemu, no kernel package, ...)
#  124  the VM did not finish within SUREFOOT_VM_TIMEOUT seconds (default 900)
#  125  the VM ended without reporting COMMAND's status (kernel panic, crash)
# Kernel and initramfs are cached in BUILD_DIR/vcan-vm/ (SUREFOOT_VM_CACHE overrides) and rebuilt
# when the kernel package or this script changes. Variables named SUREFOOT_*, CI and CYCLONEDDS_URI
# are passed into the VM.
set -euo pipefail
export LC_ALL=C  # byte-wise grep over the kernel image

readonly kMarker=SUREFOOT-VM-EXIT
readonly kModules=(can can-raw can-dev vcan virtio_pci 9pnet_virtio 9p overlay)

die_unavailable() { echo "vcan-vm: cannot run a VM here: $*" >&2; exit 77; }

if [ $# -lt 2 ]; then
  echo "usage: $0 BUILD_DIR COMMAND [ARG...]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
shift
case "$build" in
  *[[:space:]]*) die_unavailable "the build directory '$build' contains white space";;
esac
cache=${SUREFOOT_VM_CACHE:-$build/vcan-vm}
timeout_s=${SUREFOOT_VM_TIMEOUT:-900}
cpus=${SUREFOOT_VM_CPUS:-1}

for tool in qemu-system-x86_64 busybox cpio xz dpkg-deb apt-get timeout; do
  command -v "$tool" >/dev/null || die_unavailable "'$tool' is missing (scripts/debian-packages.txt lists its package)"
done
busybox_bin=$(command -v busybox)
ldd "$busybox_bin" >/dev/null 2>&1 && die_unavailable "$busybox_bin is not static (install busybox-static)"

mkdir -p "$cache"
script_hash=$(sha256sum "${BASH_SOURCE[0]}" | cut -c1-16)

# --- the kernel and initramfs, cached: reuse a complete cache without asking apt at all ---
kernel_dir=""
find_cached_kernel() {
  kernel_dir=""
  if [ -f "$cache/current" ]; then
    kernel_dir=$cache/$(cat "$cache/current")
    [ -f "$kernel_dir/stamp" ] && [ "$(cat "$kernel_dir/stamp")" = "$script_hash" ] || kernel_dir=""
  fi
}

prepare_kernel() {
  local pkg deb work tree
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
  if [ -z "$pkg" ] && [ "$(id -u)" -eq 0 ]; then
    apt-get update -qq >/dev/null 2>&1 || true
    pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
  fi
  [ -n "$pkg" ] || die_unavailable "apt knows no package behind linux-image-amd64 (run apt-get update)"
  work=$cache/$pkg
  rm -rf "$work"
  mkdir -p "$work/dl"
  echo "vcan-vm: preparing $pkg (download, unpack, initramfs) in $work" >&2
  (cd "$work/dl" && apt-get download -qq "$pkg" >/dev/null 2>&1) \
    || die_unavailable "apt-get download $pkg failed"
  deb=$(ls "$work"/dl/*.deb)
  tree=$work/tree
  mkdir -p "$tree"
  # Only the kernel image and the few module folders the VM loads.
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$tree" --wildcards \
    './boot/vmlinuz-*' \
    './lib/modules/*/kernel/net/can/*' './lib/modules/*/kernel/drivers/net/can/*' \
    './lib/modules/*/kernel/drivers/virtio/*' './lib/modules/*/kernel/net/9p/*' \
    './lib/modules/*/kernel/fs/9p/*' './lib/modules/*/kernel/fs/netfs/*' \
    './lib/modules/*/kernel/fs/fscache/*' './lib/modules/*/kernel/fs/overlayfs/*' \
    './lib/modules/*/modules.builtin' 2>/dev/null || true
  local bz offset
  bz=$(ls "$tree"/boot/vmlinuz-* 2>/dev/null | head -n 1)
  [ -n "$bz" ] || die_unavailable "$deb holds no /boot/vmlinuz-*"
  # The uncompressed kernel boots in about half the time: cut the xz stream out of the bzImage.
  offset=$(grep -obUaP '\xfd7zXZ\x00' "$bz" | head -n 1 | cut -d: -f1)
  [ -n "$offset" ] || die_unavailable "no xz stream in $bz"
  tail -c "+$((offset + 1))" "$bz" | xz -dcq --single-stream > "$work/vmlinux" 2>/dev/null || true
  [ -s "$work/vmlinux" ] || die_unavailable "could not decompress the kernel in $bz"
  build_initramfs "$work" "$tree"
  rm -rf "$work/dl" "$tree"
  echo "$script_hash" > "$work/stamp"
  echo "$pkg" > "$cache/current"
  kernel_dir=$work
}

# Module name (dashes and underscores are one) -> file; then dependency order from each .modinfo.
declare -A module_file=()
declare -A module_done=()
module_order=()
module_deps() {
  tr '\0' '\n' < "${module_file[$1]}" | grep -a -m 1 '^depends=' | cut -d= -f2 | tr ',' ' '
}
add_module() {
  local name=${1//-/_} dep
  [ -n "${module_done[$name]:-}" ] && return 0
  if [ -z "${module_file[$name]:-}" ] && grep -qE "/${name//_/[-_]}\.ko\$" $builtin_list 2>/dev/null; then
    return 0  # built into the kernel
  fi
  [ -n "${module_file[$name]:-}" ] || die_unavailable "kernel module $1 not found in the kernel package"
  module_done[$name]=1
  for dep in $(module_deps "$name"); do add_module "$dep"; done
  module_order+=("$name")
}

build_initramfs() {
  local work=$1 tree=$2 root f base name
  builtin_list=$(ls "$tree"/lib/modules/*/modules.builtin 2>/dev/null || true)
  root=$work/initramfs
  mkdir -p "$root"/{bin,dev,proc,sys,mnt/host,mnt/rw,newroot,lib/modules}
  while IFS= read -r f; do
    base=$(basename "$f")
    name=${base%%.ko*}
    module_file[${name//-/_}]=$f
  done < <(find "$tree/lib/modules" -name '*.ko*')
  for name in "${kModules[@]}"; do add_module "$name"; done
  local i=0
  for name in "${module_order[@]}"; do
    f=${module_file[$name]}
    i=$((i + 1))
    case "$f" in
      *.ko.xz) xz -dc "$f" > "$root/lib/modules/$(printf %02d $i)-$name.ko";;
      *.ko) cp "$f" "$root/lib/modules/$(printf %02d $i)-$name.ko";;
      *) die_unavailable "module $f is compressed in a way this script does not unpack";;
    esac
  done
  cp "$busybox_bin" "$root/bin/busybox"
  cat > "$root/init" <<'EOF'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in /lib/modules/*.ko; do insmod "$m" || echo "vcan-vm: insmod $m failed"; done
job=$(sed -n 's/.*surefoot.job=\([^ ]*\).*/\1/p' /proc/cmdline)
build=$(sed -n 's/.*surefoot.build=\([^ ]*\).*/\1/p' /proc/cmdline)
status=125
if mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144,ro,cache=loose hostroot /mnt/host \
   && mount -t tmpfs -o size=512m tmpfs /mnt/rw && mkdir -p /mnt/rw/upper /mnt/rw/work \
   && mount -t overlay overlay -o lowerdir=/mnt/host,upperdir=/mnt/rw/upper,workdir=/mnt/rw/work /newroot \
   && mount -t proc proc /newroot/proc && mount -t sysfs sys /newroot/sys \
   && mount -t devtmpfs dev /newroot/dev && mkdir -p /newroot/dev/shm \
   && mount -t tmpfs tmpfs /newroot/dev/shm \
   && mount -t tmpfs tmpfs /newroot/run && mkdir -p "/newroot$build" \
   && mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 buildshare "/newroot$build"; then
  ip link set lo up
  for n in 0 1 2 3; do ip link add dev vcan$n type vcan && ip link set vcan$n up; done
  chroot /newroot /bin/bash "$job"
  status=$?
else
  echo "vcan-vm: mounting the host's tree failed"
fi
echo  # the marker starts a line even after output without a final newline
echo "SUREFOOT-VM-EXIT=$status"
sync
poweroff -f
EOF
  chmod +x "$root/init"
  (cd "$root" && find . | cpio -o -H newc --quiet) > "$work/initramfs.cpio"
  rm -rf "$root"
}

# One preparation at a time per cache (two test runs may start together).
exec 9>"$cache/.lock"
flock 9
find_cached_kernel
[ -n "$kernel_dir" ] || prepare_kernel
flock -u 9

# --- the job: a script in the shared build tree, so the command needs no quoting on the kernel line ---
job=$(mktemp "$cache/job.XXXXXX")
log=$job.log
trap 'rm -f "$job" "$log"' EXIT
{
  echo "export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root"
  while IFS='=' read -r name _; do
    case "$name" in SUREFOOT_*|CI|CYCLONEDDS_URI) printf 'export %s=%q\n' "$name" "${!name}";; esac
  done < <(env)
  printf 'cd %q || exit 126\n' "$build"
  printf '%q ' "$@"
  echo
} > "$job"

start_ns=$(date +%s%N)
set +e
timeout -k 10 "$timeout_s" qemu-system-x86_64 \
  -nographic -no-reboot -nic none -m 1024 -smp "$cpus" -cpu max -accel tcg \
  -kernel "$kernel_dir/vmlinux" -initrd "$kernel_dir/initramfs.cpio" \
  -append "console=ttyS0 quiet panic=-1 surefoot.job=$job surefoot.build=$build" \
  -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap \
  -virtfs "local,path=$build,mount_tag=buildshare,security_model=none,multidevs=remap" \
  < /dev/null 2>&1 | tee "$log"
qemu_status=${PIPESTATUS[0]}
set -e
elapsed_ms=$((($(date +%s%N) - start_ns) / 1000000))
if [ "$qemu_status" -eq 124 ] || [ "$qemu_status" -eq 137 ]; then
  echo "vcan-vm: the VM did not finish within ${timeout_s} s" >&2
  exit 124
fi
code=$(tr -d '\r' < "$log" | sed -n "s/.*$kMarker=\([0-9]*\)$/\1/p" | tail -n 1)
if [ -z "$code" ]; then
  echo "vcan-vm: the VM ended without reporting the job's status (qemu exit $qemu_status)" >&2
  exit 125
fi
printf 'vcan-vm: job exited %s; the VM ran %d.%03d s\n' "$code" $((elapsed_ms / 1000)) $((elapsed_ms % 1000)) >&2
exit "$code"
