#!/usr/bin/env bash
# Runs one bare-metal image under qemu-system-arm with semihosting and checks
# how it ended. Used by mien_add_qemu_test (board.cmake).
#
#   run-qemu.sh [--qemu PATH] [--machine NAME] [--timeout SECONDS]
#               [--expect-status N] [--expect-stdout FILE] [--arg WORD]... IMAGE.elf
#
# Passes iff qemu's exit status is N (default 0: main returned 0 and the
# startup ended with SYS_EXIT ApplicationExit) and, with --expect-stdout, the
# image's semihosted stdout equals FILE byte for byte. The image's stderr
# (fault and assert reports) and qemu's own messages are shown, not compared.
# qemu is killed after SECONDS (default 60), so a hung image fails. Each
# --arg is one word of the image's semihosting command line
# (SYS_GET_CMDLINE), the first conventionally its name.
set -u
qemu=qemu-system-arm
machine=mps2-an386
seconds=60
want_status=0
want_stdout=
semihosting_args=
while [ $# -gt 1 ]; do
  case $1 in
    --qemu) qemu=$2; shift 2 ;;
    --machine) machine=$2; shift 2 ;;
    --timeout) seconds=$2; shift 2 ;;
    --expect-status) want_status=$2; shift 2 ;;
    --expect-stdout) want_stdout=$2; shift 2 ;;
    --arg) semihosting_args="$semihosting_args,arg=$2"; shift 2 ;;
    *) echo "run-qemu.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ $# -eq 1 ] || { echo "usage: run-qemu.sh [options] IMAGE.elf" >&2; exit 2; }
image=$1
[ -f "$image" ] || { echo "run-qemu.sh: no image $image" >&2; exit 2; }
[ -z "$want_stdout" ] || [ -f "$want_stdout" ] || { echo "run-qemu.sh: no expected-output file $want_stdout" >&2; exit 2; }

work=$(mktemp -d) || exit 2
trap 'rm -rf "$work"' EXIT

# stdin from /dev/null: -nographic puts qemu's monitor on stdio, and a test
# must not read the terminal. Semihosting console text (SYS_WRITE0) would go
# to qemu's stderr; hal/baremetal writes stdout through a ":tt" handle, which
# qemu maps to its own stdout.
timeout --kill-after=5 "$seconds" "$qemu" -M "$machine" -nographic \
  -semihosting-config "enable=on,target=native$semihosting_args" -kernel "$image" \
  </dev/null >"$work/stdout" 2>"$work/stderr"
status=$?

fail=0
if [ -s "$work/stderr" ]; then
  echo "--- stderr of $image:"
  cat "$work/stderr"
fi
if [ "$status" -eq 124 ] || [ "$status" -eq 137 ]; then
  echo "FAIL: $image still running after ${seconds}s (killed by timeout, status $status)"
  fail=1
elif [ "$status" -ne "$want_status" ]; then
  echo "FAIL: $image: qemu exit status $status, expected $want_status"
  fail=1
fi
if [ -n "$want_stdout" ] && ! cmp -s "$want_stdout" "$work/stdout"; then
  echo "FAIL: $image: stdout differs from $want_stdout (diff expected actual):"
  diff -u "$want_stdout" "$work/stdout" | head -n 60
  fail=1
fi
if [ "$fail" -ne 0 ] && [ -z "$want_stdout" ] && [ -s "$work/stdout" ]; then
  echo "--- stdout of $image:"
  cat "$work/stdout"
fi
[ "$fail" -eq 0 ] && echo "ok: $image exited $status${want_stdout:+, stdout matches $want_stdout}"
exit "$fail"
