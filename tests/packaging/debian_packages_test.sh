#!/usr/bin/env bash
# Every library the build links, every include folder it names and every header the compiler read
# from outside the repository must come from a Debian package that scripts/debian-packages.txt names,
# or from one they depend on (Depends and Pre-Depends: what `apt-get install --no-install-recommends`
# brings, as scripts/bootstrap.sh installs the list). Then a fresh Debian 12 machine set up from the
# list builds; a package that is only on this machine by chance fails here, in seconds.
#
#   debian_packages_test.sh BUILD_DIR [--list FILE] [--without "PKG..." --expect "PKG..."]
#
# It reads what CMake generated in BUILD_DIR (Unix Makefiles, the presets' generator): the link
# lines (CMakeFiles/T.dir/link.txt), the include flags (flags.make) and the compiler's depfiles
# (*.o.d), asks dpkg which package owns each path (`dpkg -S`, through symlinks and alternatives) and
# computes the dependency closure of the list from dpkg's database of this (installed) system.
# With --without the check runs on the list minus those packages, and this script succeeds only if
# the check fails naming exactly the --expect packages as the ones to add (the test of the test).
# Exit: 0 passed, 1 failed, 2 usage, 77 cannot check here (not Debian, another generator).
set -euo pipefail
export LC_ALL=C  # one collation for sort and comm

usage() {
  echo "usage: $0 BUILD_DIR [--list FILE] [--without \"PKG...\" --expect \"PKG...\"]" >&2
  exit 2
}
[ $# -ge 1 ] || usage
build=$(cd "$1" && pwd) || usage
shift
list=""
without=""
expect=""
while [ $# -gt 0 ]; do
  case "$1" in
    --list) [ $# -ge 2 ] || usage; list=$2; shift 2 ;;
    --without) [ $# -ge 2 ] || usage; without=$2; shift 2 ;;
    --expect) [ $# -ge 2 ] || usage; expect=$2; shift 2 ;;
    *) usage ;;
  esac
done
if [ -n "$without" ] && [ -z "$expect" ]; then usage; fi

skip() { echo "debian-packages: cannot check here: $*" >&2; exit 77; }
command -v dpkg-query >/dev/null || skip "no dpkg (not a Debian system)"
[ -f "$build/CMakeCache.txt" ] || { echo "debian-packages: $build is not a CMake build tree" >&2; exit 1; }
generator=$(sed -n 's/^CMAKE_GENERATOR:INTERNAL=//p' "$build/CMakeCache.txt")
[ "$generator" = "Unix Makefiles" ] || skip "the build tree uses '$generator'; this check reads Unix Makefiles trees"
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
source_dir=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt")
list=${list:-$source_dir/scripts/debian-packages.txt}
[ -r "$list" ] || { echo "debian-packages: cannot read the package list $list" >&2; exit 1; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# ---- what the build uses: "kind<TAB>path<TAB>target" (kind: program, library, lflag, include, header) ----
find "$build" -path '*/CMakeFiles/*.dir/*' \( -name link.txt -o -name flags.make -o -name '*.o.d' \) \
  -print0 > "$work/files"
[ -s "$work/files" ] || { echo "debian-packages: no generated build files under $build (configure it first)" >&2; exit 1; }
xargs -0 awk -v src="$source_dir/" -v bld="$build/" '
  function target(f) { sub(/\.dir\/.*/, "", f); sub(/.*\/CMakeFiles\//, "", f); return f }
  function outside(p) { return p ~ /^\// && index(p "/", src) != 1 && index(p "/", bld) != 1 }
  function emit(kind, p) { if (outside(p)) print kind "\t" p "\t" target(FILENAME) }
  FILENAME ~ /\/link\.txt$/ {
    ldirs = ""
    for (i = 1; i <= NF; i++) if ($i ~ /^-L\//) ldirs = ldirs ":" substr($i, 3)
    emit("program", $1)
    for (i = 2; i <= NF; i++) {
      if ($i ~ /^-l[^ ]/) print "lflag\t" substr($i, 3) ldirs "\t" target(FILENAME)
      else if ($i ~ /\.(so(\.[0-9]+)*|a)$/) emit("library", $i)
    }
    next
  }
  FILENAME ~ /\/flags\.make$/ && $1 ~ /^(C|CXX)_INCLUDES$/ {
    for (i = 3; i <= NF; i++) {
      if ($i == "-isystem" || $i == "-I" || $i == "-iquote") emit("include", $(++i))
      else if ($i ~ /^-I\//) emit("include", substr($i, 3))
    }
    next
  }
  FILENAME ~ /\.o\.d$/ {
    for (i = 1; i <= NF; i++) { p = $i; sub(/:$/, "", p); if (p ~ /^\//) emit("header", p) }
  }
' < "$work/files" | sort -u > "$work/used"

# -lNAME: the file the linker takes (the line's -L folders first, then the compiler's search path).
declare -A resolved=()
while IFS=$'\t' read -r spec tgt; do
  if [ -z "${resolved[$spec]+x}" ]; then
    name=${spec%%:*}
    found=""
    IFS=: read -r -a ldirs <<< "${spec#"$name"}"
    for dir in "${ldirs[@]}"; do
      for ext in so a; do
        [ -z "$found" ] && [ -n "$dir" ] && [ -e "$dir/lib$name.$ext" ] && found=$(realpath -s "$dir/lib$name.$ext")
      done
    done
    for ext in so a; do
      if [ -z "$found" ]; then
        p=$("$cxx" -print-file-name="lib$name.$ext")
        [ "$p" != "lib$name.$ext" ] && found=$(realpath -s "$p")
      fi
    done
    resolved[$spec]=${found:-"-l$name"}
  fi
  printf 'library\t%s\t%s\n' "${resolved[$spec]}" "$tgt"
done < <(awk -F'\t' '$1 == "lflag" {print $2 "\t" $3}' "$work/used") > "$work/lflags"
{ grep -v '^lflag' "$work/used" || true; cat "$work/lflags"; } | sort -u > "$work/items"
cut -f2 "$work/items" | sort -u > "$work/paths"

# ---- who owns each path: dpkg -S; for a path dpkg does not know, the first link of its symlink chain
# that dpkg knows (a -dev package's libfoo.so, not the runtime package's libfoo.so.1.2 it points
# to), its /usr-merged twin, or for an alternative every choice (a fresh machine gets one of them) ----
owners_of() {  # args: paths; stdout: "path<TAB>pkg" for each owning package
  [ $# -gt 0 ] || return 0
  printf '%s\n' "$@" | xargs -r -d '\n' dpkg-query -S 2>/dev/null | grep -v '^diversion by' |
    awk '{ i = index($0, ": "); p = substr($0, i + 2); n = split(substr($0, 1, i - 1), pk, ", ");
           for (j = 1; j <= n; j++) { sub(/:.*/, "", pk[j]); print p "\t" pk[j] } }' || true
}
usr_twin() {  # the same file's other name on a merged-/usr system
  case "$1" in
    /usr/lib/*|/usr/lib64/*|/usr/bin/*|/usr/sbin/*) echo "${1#/usr}" ;;
    /lib/*|/lib64/*|/bin/*|/sbin/*) echo "/usr$1" ;;
  esac
}
mapfile -t known < <(grep -v '^-l' "$work/paths")
owners_of "${known[@]}" > "$work/owners"
# For each path dpkg does not know: "path<TAB>rank<TAB>candidate", rank 1, 2, ... along its symlink
# chain (each link and its twin), an alternative's choices sharing one rank; then one dpkg call.
while IFS= read -r p; do
  q=$p
  for rank in 1 2 3 4 5 6 7 8; do
    printf '%s\t%d\t%s\n' "$p" "$rank" "$q"
    twin=$(usr_twin "$q")
    [ -n "$twin" ] && printf '%s\t%d\t%s\n' "$p" "$rank" "$twin"
    [ -L "$q" ] || break
    t=$(readlink -- "$q")
    case "$t" in /*) ;; *) t=$(dirname -- "$q")/$t ;; esac
    if [[ "$t" == /etc/alternatives/* ]]; then
      # The current choice first: the message names the package this machine links.
      update-alternatives --query "${t#/etc/alternatives/}" 2>/dev/null |
        sed -n "s|^Value: |$p\t$((rank + 1))\t|p; s|^Alternative: |$p\t$((rank + 1))\t|p"
      break
    fi
    q=$t
  done
done < <(printf '%s\n' "${known[@]}" | comm -23 - <(cut -f1 "$work/owners" | sort -u)) > "$work/chains"
mapfile -t candidates < <(cut -f3 "$work/chains" | sort -u)
owners_of "${candidates[@]}" |
  awk -F'\t' 'NR == FNR { owner[$1] = owner[$1] " " $2; next }
              $3 in owner && (!($1 in best) || $2 <= best[$1]) { best[$1] = $2; o[$1] = o[$1] owner[$3] }
              END { for (p in o) { n = split(o[p], pk, " "); for (j = 1; j <= n; j++) print p "\t" pk[j] } }' \
    - "$work/chains" >> "$work/owners"

# ---- the closure of the list over Pre-Depends and Depends, on this system's dpkg database ----
dpkg-query -W -f='${Package}\t${db:Status-Status}\t${Pre-Depends}, ${Depends}\t${Provides}\n' > "$work/status"
closure() {  # $1: the list file; stdout: the packages; "MISSING pkg" for listed ones not installed
  grep -vE '^\s*(#|$)' "$1" | tr -d ' \t' | awk -F'\t' '
    function name(s) { sub(/\(.*/, "", s); gsub(/[ \t]/, "", s); sub(/:.*/, "", s); return s }
    NR == FNR { if ($1 != "") seed[++nseed] = $1; next }
    $2 == "installed" {
      installed[$1] = 1; deps[$1] = deps[$1] ", " $3
      n = split($4, pv, ","); for (i = 1; i <= n; i++) { v = name(pv[i]); if (v != "") prov[v] = prov[v] " " $1 }
    }
    function add(p) { if (!(p in in_closure)) { in_closure[p] = 1; queue[++tail] = p } }
    END {
      for (i = 1; i <= nseed; i++) { if (seed[i] in installed) add(seed[i]); else print "MISSING " seed[i] }
      for (head = 1; head <= tail; head++) {
        ng = split(deps[queue[head]], group, ",")
        for (g = 1; g <= ng; g++) {
          na = split(group[g], alt, "|")
          for (a = 1; a <= na; a++) {
            d = name(alt[a]); if (d == "") continue
            if (d in installed) add(d)
            if (d in prov) { np = split(prov[d], pp, " "); for (k = 1; k <= np; k++) add(pp[k]) }
          }
        }
      }
      for (p in in_closure) print p
    }' - "$work/status"
}

# check LIST: prints the verdict; returns 1 when a used path is not brought in by LIST.
check() {
  closure "$1" > "$work/closure"
  if grep -q '^MISSING ' "$work/closure"; then
    echo "debian-packages: listed in $list but not installed here (scripts/bootstrap.sh installs them):" \
      "$(sed -n 's/^MISSING //p' "$work/closure" | tr '\n' ' ')"
    return 1
  fi
  awk -F'\t' -v listname="$list" '
    function add(pkg, kind, p, t,   key) {
      key = pkg SUBSEP kind SUBSEP p
      if (!(key in nusers)) { files[pkg, kind] = files[pkg, kind] SUBSEP p; count[pkg, kind]++ }
      if (nusers[key]++ < 3) users[key] = users[key] (nusers[key] > 1 ? ", " : "") t
      else if (nusers[key] == 4) users[key] = users[key] ", ..."
      missing[pkg] = 1
    }
    FILENAME == ARGV[1] { ok[$1] = 1; next }
    FILENAME == ARGV[2] { owners[$1] = owners[$1] " " $2; next }
    {
      kind = $1; p = $2; t = $3
      if (!((kind, p) in seen)) { seen[kind, p] = 1; used[kind]++ }
      if (p ~ /^-l/) { add("(no file on this system)", kind, p, t); next }
      if (!(p in owners)) { add("(no Debian package owns it)", kind, p, t); next }
      n = split(owners[p], pk, " "); good = 0
      for (j = 1; j <= n; j++) { if (pk[j] in ok) good = 1; pkgs[pk[j]] = 1 }
      if (!good) add(pk[1], kind, p, t)
    }
    END {
      if (length(missing) == 0) {
        printf "debian-packages: %d libraries, %d include folders, %d headers and %d programs from %d Debian packages, all brought in by %s\n",
          used["library"], used["include"], used["header"], used["program"], length(pkgs), listname
        exit 0
      }
      print "debian-packages: the build uses files that " listname " does not bring in (neither a package it names nor one they depend on provides them):"
      verb["library"] = "linked by"; verb["include"] = "include folder of"; verb["program"] = "run for"
      verb["header"] = "included by"
      for (pkg in missing) {
        line = ""
        for (k = 1; k <= 4; k++) {
          kind = k == 1 ? "library" : k == 2 ? "include" : k == 3 ? "program" : "header"
          if (!((pkg, kind) in count)) continue
          n = split(files[pkg, kind], f, SUBSEP)
          if (kind == "header") {
            what = count[pkg, kind] == 1 ? "header " f[2] : count[pkg, kind] " headers, such as " f[2]
            line = line "; " what " (" verb[kind] " " users[pkg SUBSEP kind SUBSEP f[2]] ")"
            continue
          }
          for (i = 2; i <= n && i <= 5; i++)
            line = line "; " kind " " f[i] " (" verb[kind] " " users[pkg SUBSEP kind SUBSEP f[i]] ")"
          if (n > 5) line = line "; and " (n - 5) " more of its " kind " files"
        }
        print "  " pkg ": " substr(line, 3)
      }
      print "add each package named above to " listname " (a fresh machine installs only what it lists)"
      exit 1
    }' "$work/closure" "$work/owners" "$work/items"
}

if [ -z "$without" ]; then
  check "$list"
  exit $?
fi

# The test of the test: the list without some packages must fail, naming exactly the expected ones.
grep -vxF -f <(tr ' ' '\n' <<< "$without" | sed '/^$/d') "$list" > "$work/reduced" || true
status=0
check "$work/reduced" > "$work/verdict" || status=$?
cat "$work/verdict"
named=$(sed -nE 's/^  ([^ :]+):.*/\1/p' "$work/verdict" | sort | paste -sd' ' -)
wanted=$(tr ' ' '\n' <<< "$expect" | sed '/^$/d' | sort | paste -sd' ' -)
if [ "$status" -eq 1 ] && [ "$named" = "$wanted" ]; then
  echo "debian-packages: as expected, the list without $without fails, naming $wanted"
  exit 0
fi
echo "debian-packages: the list without '$without' should fail naming exactly '$wanted'; it exited $status naming '$named'" >&2
exit 1
