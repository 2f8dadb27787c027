#!/usr/bin/env bash
# The fresh-machine check (CI runs it, .ci/run): the README's two commands must work unaided on a
# fresh Debian 12 machine, from a clean clone of the commit under test.
#   root:     debootstrap --variant=minbase bookworm into a new folder, from the host's own apt
#             sources (as apt itself reads them: one-line and deb822 files; Debian's main from the
#             bookworm, bookworm-updates and bookworm-security entries), then a clone of the commit
#             at /work/main in it;
#   in it:    mounts proc, sys, dev, dev/pts and a private /dev/shm, then as root with a clean
#             environment (env -i: what a root login has), from the clone:
#               SUREFOOT_REQUIRE_VCAN=1 SUREFOOT_REQUIRE_MATPLOTLIB=1 scripts/run-tests.sh
#                                                 (set-up, build, all tests, hil in the VM)
#               scripts/run-demo.sh --duration SECONDS          (the main job, short)
#   always:   unmounts and removes the folder, whatever happened; exits 0 only if both commands did.
# Everything after the host-side preparation runs in a private mount and PID namespace, so that no
# mount or process outlives the check even if it is killed; folders left by a killed earlier check
# are unmounted and removed at the start. Prints each step's wall time at the end.
#
#   scripts/fresh-machine-check.sh [--commit REV] [--demo-duration SECONDS] [--print-sources]
#
# Needs root, debootstrap (installed with apt-get if missing) and network access to the mirror.
# Environment:
#   SUREFOOT_FRESH_DIR     parent folder of the root (default /var/tmp; needs about 6 GB)
#   SUREFOOT_FRESH_CCACHE  auto (default): when the host has ccache and a cache, the root gets
#                          Debian's ccache package and the host's cache and settings, and the build
#                          compiles through it (CMAKE_C/CXX_COMPILER_LAUNCHER=ccache are then the only
#                          variables beyond a root login's); 0: never
#   SUREFOOT_FRESH_MIRROR  the Debian mirror to use when the host's apt sources name none
#   SUREFOOT_FRESH_TIMEOUT longest run of each command, in minutes (default 80)
set -euo pipefail
readonly kSuite=bookworm
readonly kClone=/work/main  # where the project's checkout lives on the development machines
self=$(realpath "${BASH_SOURCE[0]}")
repo=$(cd "$(dirname "$self")/.." && pwd)

log() { echo "fresh-machine-check: $*" >&2; }
die() { log "$*"; exit 1; }
hms() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }

# ---------------------------------------------------------------------------------------------
# Inside the namespace (the script runs itself with --inside WORK after preparing WORK).
# ---------------------------------------------------------------------------------------------
if [ "${1:-}" = --inside ]; then
  work=$2
  # shellcheck source=/dev/null
  . "$work/settings"
  root=$work/root
  mounted=()
  unmount_all() {
    local i
    for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
      umount "${mounted[i]}" 2>/dev/null || umount -l "${mounted[i]}" 2>/dev/null || true
    done
    mounted=()
  }
  trap unmount_all EXIT
  trap 'exit 143' TERM INT HUP
  step() {  # step NAME SECONDS: recorded for the summary, with the machine's load (a shared one)
    local load
    load=$(cut -d' ' -f1-3 /proc/loadavg)
    echo "$1 $2 ${load// /,}" >> "$work/times"
    log "step $1 took $(hms "$2") (load average then: $load)"
  }

  log "root: debootstrap --variant=minbase $kSuite from $mirror"
  start=$SECONDS
  include=()
  [ "$need_ca" = 1 ] && include=(--include=ca-certificates)
  if ! debootstrap --variant=minbase --components=main "${include[@]}" "$kSuite" "$root" "$mirror" \
       > "$work/debootstrap.log" 2>&1; then
    tail -n 30 "$work/debootstrap.log" >&2
    die "debootstrap failed (its log's end is above)"
  fi
  # What a Debian 12 machine has that debootstrap does not write: the full apt sources, /etc/hosts.
  cp "$work/sources.list" "$root/etc/apt/sources.list"
  [ -s "$work/apt-proxy.conf" ] && cp "$work/apt-proxy.conf" "$root/etc/apt/apt.conf.d/01proxy"
  printf '127.0.0.1\tlocalhost\n::1\t\tlocalhost ip6-localhost ip6-loopback\n' > "$root/etc/hosts"
  mkdir -p "$root$(dirname "$kClone")"
  git clone --quiet --no-checkout "$repo" "$root$kClone"
  git -C "$root$kClone" cat-file -e "$commit^{commit}" 2>/dev/null ||
    git -C "$root$kClone" fetch --quiet "$repo" "$commit"
  git -C "$root$kClone" -c advice.detachedHead=false checkout --quiet --detach "$commit"
  log "root: $(du -sh "$root" | cut -f1) at $root, $(git -C "$root$kClone" log -1 --format='%h %s' | cut -c1-80)"

  mount_at() {  # mount_at WHAT WHERE OPTIONS...: mounted in this namespace, unmounted on exit
    mkdir -p "$2"; mount "${@:3}" "$1" "$2"; mounted+=("$2")
  }
  mount_at proc "$root/proc" -t proc
  mount_at sysfs "$root/sys" -t sysfs
  mount_at /dev "$root/dev" --bind
  mount_at /dev/pts "$root/dev/pts" --bind
  mount_at shm "$root/dev/shm" -t tmpfs -o mode=1777,nosuid,nodev
  step root $((SECONDS - start))

  login_env=(PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/root
             USER=root LOGNAME=root SHELL=/bin/bash LANG=C.UTF-8 "TERM=${TERM:-dumb}")
  timeout_s=$((timeout_min * 60))
  # in_root [VAR=VALUE...] COMMAND...: as root in the root, with a login's environment only.
  in_root() { timeout -k 30 "$timeout_s" chroot "$root" /usr/bin/env -i "${login_env[@]}" "$@"; }
  # readme_command NAME COMMAND...: one of the README's commands from the clone, its output also
  # in WORK/NAME.log; sets command_status (124: it ran longer than SUREFOOT_FRESH_TIMEOUT).
  readme_command() {
    local name=$1
    shift
    log "$name: $* (env -i ${login_env[*]})"
    set +e
    in_root "$@" 2>&1 | tee "$work/$name.log"
    command_status=${PIPESTATUS[0]}
    set -e
    [ "$command_status" -eq 124 ] && log "$name: stopped after $timeout_min min (SUREFOOT_FRESH_TIMEOUT)"
    return 0
  }

  if [ -n "$ccache_dir" ]; then
    start=$SECONDS
    log "ccache: Debian's ccache in the root, with the host's cache $ccache_dir"
    in_root sh -c 'apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -qq --no-install-recommends ccache >/dev/null' || die "installing ccache failed"
    mount_at "$ccache_dir" "$root$ccache_dir" --bind
    cp "$work/ccache.conf" "$root/etc/ccache.conf"
    echo "stats_log = /var/log/ccache-stats.log" >> "$root/etc/ccache.conf"  # this build's own counts
    login_env+=(CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache)
    step ccache $((SECONDS - start))
  fi

  status=0
  start=$SECONDS
  readme_command tests SUREFOOT_REQUIRE_VCAN=1 SUREFOOT_REQUIRE_MATPLOTLIB=1 /bin/bash -c "cd $kClone && exec scripts/run-tests.sh"
  tests_status=$command_status
  tests_s=$((SECONDS - start))
  packages_s=$(sed -nE 's/^bootstrap: installed [0-9]+ packages in ([0-9]+) s$/\1/p' "$work/tests.log" | head -n 1)
  build_s=$(sed -nE 's/^bootstrap: (configured and built|the build) .* (in|after) ([0-9]+) s(:.*)?$/\3/p' "$work/tests.log" | head -n 1)
  step packages "${packages_s:-0}"
  step build "${build_s:-0}"
  step tests $((tests_s - ${packages_s:-0} - ${build_s:-0}))
  if [ -n "$ccache_dir" ]; then
    log "ccache in the root: $(in_root ccache --show-log-stats 2>/dev/null | tr -s ' ' | paste -sd';' -)"
  fi
  if [ "$tests_status" -ne 0 ]; then
    log "tests: scripts/run-tests.sh exited $tests_status"
    status=1
  fi

  start=$SECONDS
  readme_command demo /bin/bash -c "cd $kClone && exec scripts/run-demo.sh --duration $demo_duration"
  demo_status=$command_status
  step demo $((SECONDS - start))
  for f in metrics.json telemetry.csv; do
    if [ "$demo_status" -eq 0 ] && [ ! -s "$root$kClone/out/demo/$f" ]; then
      log "demo: it exited 0 but wrote no out/demo/$f"
      demo_status=1
    fi
  done
  if [ "$demo_status" -ne 0 ]; then
    log "demo: scripts/run-demo.sh exited $demo_status"
    status=1
  fi
  summary=$(grep -E '^surefoot tests: ' "$work/tests.log" | tail -n 1 || true)
  printf '%s=%q\n' tests_status "$tests_status" demo_status "$demo_status" \
    summary "${summary#surefoot tests: }" > "$work/result"
  exit "$status"
fi

# ---------------------------------------------------------------------------------------------
# On the host.
# ---------------------------------------------------------------------------------------------
commit=HEAD
demo_duration=20
print_sources=0
while [ $# -gt 0 ]; do
  case "$1" in
    --commit) [ $# -ge 2 ] || die "--commit needs a revision"; commit=$2; shift 2 ;;
    --demo-duration)
      [[ "${2:-}" =~ ^[0-9]+$ ]] && [ "$2" -ge 1 ] && [ "$2" -le 600 ] ||
        die "--demo-duration ${2:-}: expected whole seconds from 1 to 600"
      demo_duration=$2; shift 2 ;;
    --print-sources) print_sources=1; shift ;;
    -h|--help) sed -n '2,31p' "$self" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument $1 (see --help)" ;;
  esac
done
timeout_min=${SUREFOOT_FRESH_TIMEOUT:-80}
[[ "$timeout_min" =~ ^[0-9]+$ ]] && [ "$timeout_min" -ge 1 ] ||
  die "SUREFOOT_FRESH_TIMEOUT=$timeout_min: expected whole minutes, at least 1"

# The host's apt sources, parsed by apt itself (so one-line .list and deb822 .sources files, options,
# Enabled: no and comments are all handled as apt does): "URI RELEASE" of each deb entry with main.
mapfile -t entries < <(apt-get indextargets --no-release-info \
    --format '$(TARGET_OF) $(REPO_URI) $(RELEASE) $(COMPONENT)' 2>/dev/null |
  awk '$1 == "deb" && $4 == "main" && !seen[$2 " " $3]++ {print $2, $3}')
mirror="" updates="" security=""
for entry in "${entries[@]}"; do
  read -r uri release <<< "$entry"
  case "$release" in
    "$kSuite") mirror=${mirror:-$uri} ;;
    */updates|*-security) security=${security:-$uri} ;;
    *-updates) updates=${updates:-$uri} ;;
  esac
done
if [ -z "$mirror" ]; then  # a host on another Debian release (or "stable" names): its Debian mirror
  for entry in "${entries[@]}"; do
    read -r uri release <<< "$entry"
    case "$release" in *-*|*/*) ;; *) mirror=${mirror:-$uri} ;; esac
  done
fi
mirror=${SUREFOOT_FRESH_MIRROR:-$mirror}
[ -n "$mirror" ] || die "the host's apt sources name no Debian mirror with main; set SUREFOOT_FRESH_MIRROR"
sources="deb $mirror $kSuite main"$'\n'
[ -n "$updates" ] && sources+="deb $updates $kSuite-updates main"$'\n'
[ -n "$security" ] && sources+="deb $security $kSuite-security main"$'\n'
if [ "$print_sources" = 1 ]; then
  printf '%s' "$sources"
  exit 0
fi
[ -n "$security" ] || log "note: the host's apt sources have no security entry; the root has none either"

[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, mounts, chroot)"
commit=$(git -C "$repo" rev-parse --verify "$commit^{commit}") || die "no commit $commit in $repo"
[ -z "$(git -C "$repo" status --porcelain --untracked-files=no)" ] ||
  log "note: $repo has uncommitted changes; the check uses commit ${commit:0:12} only"
if ! command -v debootstrap >/dev/null; then
  log "installing debootstrap on the host"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null ||
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null; } ||
    die "cannot install debootstrap"
fi
for tool in git unshare setpriv chroot timeout; do
  command -v "$tool" >/dev/null || die "'$tool' is missing on the host"
done

parent=${SUREFOOT_FRESH_DIR:-/var/tmp}
mkdir -p "$parent"
parent=$(cd "$parent" && pwd)

# Mount points at or under $1 in this namespace, deepest first.
mounts_under() {
  awk -v d="$1" '{ p = $5; gsub(/\\040/, " ", p); if (p == d || index(p, d "/") == 1) print p }' \
    /proc/self/mountinfo | awk '{ print length($0) "\t" $0 }' | sort -rn | cut -f2-
}
# Unmounts whatever is mounted under $1 and removes it; refuses while anything stays mounted, so that
# a bind-mounted /dev is never deleted through.
remove_tree() {
  local dir=$1 m
  while IFS= read -r m; do
    umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || true
  done < <(mounts_under "$dir")
  if [ -n "$(mounts_under "$dir")" ]; then
    log "cannot unmount everything under $dir; left in place: $(mounts_under "$dir" | tr '\n' ' ')"
    return 1
  fi
  rm -rf --one-file-system "$dir"
}
starttime() {  # of process $1, in clock ticks since boot (field 22 of its stat; comm may hold spaces)
  sed 's/.*) //' "/proc/$1/stat" 2>/dev/null | cut -d' ' -f20
}
alive() {  # alive PID STARTTIME: the process that wrote an owner file still runs
  [ -n "$1" ] && [ "$(starttime "$1")" = "$2" ]
}

# Folders of earlier checks whose owner is gone (killed): unmount and remove them first.
for old in "$parent"/surefoot-fresh.*; do
  [ -d "$old" ] || continue
  read -r pid stime < "$old/owner" 2>/dev/null || { pid=0; stime=0; }
  alive "$pid" "$stime" && continue
  log "removing the folder of an earlier check that did not finish: $old"
  remove_tree "$old" || true
done

work=$(mktemp -d "$parent/surefoot-fresh.XXXXXX")
echo "$$ $(starttime $$)" > "$work/owner"
inner=""
cleanup() {
  local status=$?
  trap - EXIT INT TERM HUP
  if [ -n "$inner" ] && kill -0 "$inner" 2>/dev/null; then
    kill -TERM "$inner" 2>/dev/null || true
    sleep 2
    kill -KILL "$inner" 2>/dev/null || true
    wait "$inner" 2>/dev/null || true
  fi
  local start=$SECONDS
  remove_tree "$work" || status=1
  log "removed $work in $((SECONDS - start)) s"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP

printf '%s' "$sources" > "$work/sources.list"
need_ca=0
grep -q 'https://' "$work/sources.list" && need_ca=1
# An apt proxy the host uses, for debootstrap and for apt in the root.
proxy=""
eval "$(apt-config shell proxy Acquire::http::Proxy 2>/dev/null)" || proxy=""
: > "$work/apt-proxy.conf"
if [ -n "$proxy" ]; then
  export http_proxy=$proxy
  echo "Acquire::http::Proxy \"$proxy\";" > "$work/apt-proxy.conf"
fi
ccache_dir=""
if [ "${SUREFOOT_FRESH_CCACHE:-auto}" != 0 ] && command -v ccache >/dev/null; then
  dir=$(ccache --get-config cache_dir 2>/dev/null || true)
  if [ -n "$dir" ] && [ -d "$dir" ] && [ -n "$(ls -A "$dir" 2>/dev/null)" ]; then
    ccache_dir=$dir
    # The host's own settings (file or environment), so that the same compilations hit.
    ccache -p | awk '$1 != "(default)" { sub(/^\([^)]*\) /, ""); print }' > "$work/ccache.conf"
    grep -q '^cache_dir' "$work/ccache.conf" || echo "cache_dir = $dir" >> "$work/ccache.conf"
  fi
fi
{
  printf '%s=%q\n' repo "$repo" commit "$commit" mirror "$mirror" need_ca "$need_ca" \
    ccache_dir "$ccache_dir" demo_duration "$demo_duration" timeout_min "$timeout_min"
} > "$work/settings"

log "commit ${commit:0:12} in a fresh Debian 12 root at $work/root; apt sources:"
sed 's/^/    /' "$work/sources.list" >&2
started=$SECONDS
set +e
# PID 1 of the new PID namespace is this script again; when it ends, every process in the namespace
# ends, and with them the namespace's mounts. setpriv: the namespace dies with this script.
setpriv --pdeathsig KILL -- unshare --mount --propagation private --pid --fork --kill-child \
  -- "$self" --inside "$work" &
inner=$!
wait "$inner"
status=$?
inner=""
set -e
total=$((SECONDS - started))

tests_status=1 demo_status=1 summary=""
# shellcheck source=/dev/null
[ -f "$work/result" ] && . "$work/result"
echo
echo "fresh-machine-check: commit ${commit:0:12}, wall time per step on $(nproc) cores (load average 1/5/15 min at the step's end)"
while read -r name seconds load; do
  case "$name" in
    root) what="debootstrap --variant=minbase $kSuite, apt sources, clone, mounts" ;;
    ccache) what="Debian's ccache in the root, the host's cache mounted" ;;
    packages) what="scripts/run-tests.sh: bootstrap's apt-get install of the list" ;;
    build) what="scripts/run-tests.sh: bootstrap's configure and build (preset release)" ;;
    tests) what="scripts/run-tests.sh: ctest, then the hil tests in the VM (${summary:-no summary})" ;;
    demo) what="scripts/run-demo.sh --duration $demo_duration (its set-up finds everything done)" ;;
    *) what="" ;;
  esac
  printf '  %-9s %8s  %-14s  %s\n' "$name" "$(hms "$seconds")" "${load//,/ }" "$what"
done < <(cat "$work/times" 2>/dev/null)
printf '  %-9s %8s\n' total "$(hms "$total")"
if [ "$status" -eq 0 ]; then
  echo "fresh-machine-check: PASSED: both README commands succeeded on a fresh Debian 12 root"
else
  echo "fresh-machine-check: FAILED (run-tests.sh exit $tests_status, run-demo.sh exit $demo_status)"
fi
exit "$status"
