#!/usr/bin/env bash
# Usage: compare-output.sh EXPECTED -- COMMAND...   passes iff COMMAND's stdout equals EXPECTED.
set -u
expected=$1; shift; [ "$1" = "--" ] && shift
out=$("$@") || { echo "command failed: $*"; exit 1; }
if [ "$out" != "$(cat "$expected")" ]; then
  echo "output differs from $expected:"; diff <(printf '%s\n' "$out") "$expected"; exit 1
fi
echo "matches $expected ($(wc -l <"$expected") lines)"
