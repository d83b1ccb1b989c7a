#!/usr/bin/env bash
# A compiler and linker launcher: runs the command, and when LAZO_COMPILE_LOG names a file,
# appends one line for it there:
#   <start, epoch s> <end, epoch s> <CPU s, user + sys> <wall s> <folder> <output file>
# tools/build-times.sh sets it up (CMAKE_<LANG>_COMPILER_LAUNCHER, CMAKE_CXX_LINKER_LAUNCHER).
set -u
if [ -z "${LAZO_COMPILE_LOG:-}" ]; then exec "$@"; fi
out=unknown
prev=
for a in "$@"; do
  [ "$prev" = "-o" ] && out=$a
  prev=$a
done
start=$(date +%s.%N)
times=$(mktemp)
TIMEFORMAT='%3R %3U %3S'
# bash's own `time`: the compiler's stderr goes on to ours (fd 3), the timing to the file.
{ time "$@" 2>&3; } 3>&2 2>"$times"
rc=$?
read -r wall user sys <"$times"
rm -f "$times"
awk -v s="$start" -v e="$(date +%s.%N)" -v u="$user" -v y="$sys" -v w="$wall" -v d="$PWD" \
  -v o="$out" 'BEGIN { printf "%.3f %.3f %.3f %.3f %s %s\n", s, e, u + y, w, d, o }' \
  >>"$LAZO_COMPILE_LOG"
exit $rc
