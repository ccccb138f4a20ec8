#!/bin/sh
# Valgrind (memcheck, full leak check) over every bundled scene: raylab
# check, and raylab rays --all on a few rays.  Not part of make test (it
# takes about a minute); run by hand: sh tests/valgrind.sh [RAYLAB].
# Exit 1 on any memcheck error or definite/indirect leak.
set -u
RAYLAB=${1:-build/raylab}
command -v valgrind >/dev/null 2>&1 || { echo "valgrind: not installed (apt-get install valgrind)" >&2; exit 1; }
vg="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect"
bad=0
for s in scenes/*.rl; do
  $vg "$RAYLAB" check --quiet "$s" > /dev/null 2> /tmp/raylab-vg.$$
  rc1=$?
  printf '6 0 0 -4 0 1\n-2 0.5 0 1 0 0\n0 0 10 0 0 -1\n1 1 1 1 2 3\n' |
    $vg "$RAYLAB" rays "$s" --all > /dev/null 2>> /tmp/raylab-vg.$$
  rc2=$?
  if [ $rc1 = 99 ] || [ $rc2 = 99 ]; then
    echo "valgrind $s: errors"; cat /tmp/raylab-vg.$$; bad=1
  else
    echo "valgrind $s: clean"
  fi
done
rm -f /tmp/raylab-vg.$$
exit $bad
