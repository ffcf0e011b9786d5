#!/usr/bin/env bash
# Usage: check-example-hashes.sh GOLDEN SOURCE_DIR -- MIEN_COMMAND...
# GOLDEN lines: "<script path relative to SOURCE_DIR> <hash>". Passes iff
# `mien frames SCRIPT --format hash` prints each hash.
set -u
golden=$1; src=$2; shift 2; [ "$1" = "--" ] && shift
fail=0; n=0
while read -r path want; do
  [ -z "$path" ] && continue
  got=$("$@" frames "$src/$path" --format hash) || { echo "FAIL $path: exit $?"; fail=1; continue; }
  n=$((n + 1))
  if [ "$got" = "$want" ]; then echo "ok   $path $got"; else echo "FAIL $path: $got, golden $want"; fail=1; fi
done <"$golden"
[ $n -gt 0 ] || { echo "no hashes checked"; exit 1; }
exit $fail
