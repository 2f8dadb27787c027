#!/usr/bin/env bash
# The include rule of docs/architecture.md ("Folders and what each may include"), checked over
# every #include line of the project's C++ files:
#   scripts/check-includes.sh [ROOT]     (ROOT: the repository, default this script's)
# Prints each include that breaks the rule as FILE:LINE: ... and exits 1 if there is any, 0 if
# there is none. tests/, bench/ and fuzz/ may include anything; a top-level folder with C++ files that has
# no rule here fails too, so that a new folder gets its line in docs/architecture.md and here.
set -euo pipefail
root=${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}

# The layers, lowest first: a library folder may include the folders before it in this list.
# (model <- estimation, terrain <- mpc, wbc <- probing <- daemon; config and hal below them.)
layers=(config model hal estimation terrain mpc wbc probing)
declare -A allowed=()
below=""
for folder in "${layers[@]}"; do
  allowed[$folder]=$below
  below="$below $folder"
done
# Beside the layers: sim implements hal (and knows nothing above it); idl is the DDS wrapper;
# daemon assembles the controller; client is surefootctl.
allowed[sim]="config model hal"
allowed[idl]=""
allowed[daemon]="$below idl"
allowed[client]="$below idl daemon"
# Files above their folder's layer: the simulator's adapters of the controller (library
# sim_daemon) may include what daemon/ may, and daemon/; a program's main file (*_main.cc) wires
# parts together and may include any library folder.
adapters="sim/daemon_controller.h sim/daemon_controller.cc sim/wbc_controller.h sim/wbc_controller.cc"
all_folders="${layers[*]} sim idl daemon client"
# Middleware and simulator headers: only these folders may include them.
dds_folders="idl daemon client"
ode_folders="sim"

violations=0
report() {
  echo "$1: $2 (docs/architecture.md, \"Folders and what each may include\")"
  violations=$((violations + 1))
}
contains() { [[ " $1 " == *" $2 "* ]]; }

while IFS= read -r -d '' file; do
  rel=${file#"$root"/}
  folder=${rel%%/*}
  [ "$folder" = "$rel" ] && continue  # a file at the top level
  case $folder in tests | bench | fuzz | build | out | .git) continue ;; esac
  if [ -z "${allowed[$folder]+set}" ]; then
    report "$rel" "folder $folder/ has no include rule"
    continue
  fi
  may=${allowed[$folder]}
  if contains "$adapters" "$rel"; then
    may="${allowed[daemon]} daemon"
  elif [[ $rel == *_main.cc ]]; then
    may=$all_folders
  fi
  line_number=0
  while IFS= read -r line; do
    line_number=$((line_number + 1))
    [[ $line =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*([\"\<])([^\"\>]+) ]] || continue
    path=${BASH_REMATCH[2]}
    if [ "${BASH_REMATCH[1]}" = "<" ]; then
      case $path in
        dds/*) contains "$dds_folders" "$folder" ||
                 report "$rel:$line_number" "$folder/ may not include <$path>: only $dds_folders know DDS" ;;
        ode/*) contains "$ode_folders" "$folder" ||
                 report "$rel:$line_number" "$folder/ may not include <$path>: only $ode_folders knows ODE" ;;
      esac
      continue
    fi
    target=${path%%/*}
    [ "$target" = "$path" ] && continue           # a file beside it, or generated
    [ "$target" = "$folder" ] && continue
    [ -z "${allowed[$target]+set}" ] && [ "$target" != tests ] && [ "$target" != bench ] && continue
    contains "$may" "$target" ||
      report "$rel:$line_number" "$folder/ may not include \"$path\" (allowed:${may:- nothing of the project})"
  done <"$file"
done < <(find "$root" \( -path "$root/build" -o -path "$root/out" -o -path "$root/.git" \) -prune -o \
           -type f \( -name '*.h' -o -name '*.cc' -o -name '*.hpp' -o -name '*.cpp' -o -name '*.h.in' \) \
           -print0 | sort -z)

if ((violations > 0)); then
  echo "check-includes: $violations include(s) break the rule"
  exit 1
fi
echo "check-includes: every include keeps the rule"
