#!/usr/bin/env bash
# Fails if an ARM archive or object holds floating point: an FPv4 (VFP)
# instruction in its code, or a call into the soft-float or libm routines
# that the compiler emits for arithmetic the FPU lacks (double on an M4F).
# The engine's tick path must hold neither (DESIGN.md: no floats).
#   check-no-float.sh OBJDUMP NM FILE...             pass: none found
#   check-no-float.sh --expect REGEX OBJDUMP NM FILE...
#                                                    pass only if a finding matches REGEX
#                                                    (the check's own test: it can fail)
set -uo pipefail
expect=""
if [ "${1:-}" = "--expect" ]; then expect=$2; shift 2; fi
[ $# -ge 3 ] || { echo "usage: check-no-float.sh [--expect REGEX] OBJDUMP NM FILE..." >&2; exit 2; }
objdump=$1; nm=$2; shift 2

findings=$(
  for f in "$@"; do
    # Thumb-2 on a Cortex-M4: every mnemonic that starts with "v" is an FPU
    # (VFP) instruction: vadd.f32, vldr, vmov, vcvt, vpush ...
    "$objdump" -d --no-show-raw-insn "$f" | awk -v file="$(basename "$f")" '
      /^[0-9a-f]+ <.*>:$/ { fn = $2 }
      /^[ \t]+[0-9a-f]+:\t/ { split($0, part, "\t"); if (part[2] ~ /^v[a-z]/) print file ": " fn " " part[2] " " part[3] }'
    # Undefined symbols: the EABI soft-float helpers (__aeabi_dadd, __aeabi_fmul,
    # __aeabi_i2d, __aeabi_ul2f ...), libgcc's names for them (__adddf3,
    # __fixsfsi, __floatsidf ...) and libm's functions.
    "$nm" -u "$f" 2>/dev/null | awk -v file="$(basename "$f")" '
      $NF ~ /^__aeabi_(d|f|[a-z]*2[df]$)/ || $NF ~ /^__(add|sub|mul|div|neg|fix|fixuns|float|floatun|extend|trunc|eq|ne|lt|le|gt|ge|cmp|unord)[sdt]f/ ||
      $NF ~ /^(sqrt|exp|exp2|log|log2|log10|pow|sin|cos|tan|atan2?|floor|ceil|round|fabs|fmod)f?$/ { print file ": calls " $NF }' | sort -u
  done
)

if [ -n "$expect" ]; then
  printf '%s\n' "$findings" | head -n 20
  if printf '%s\n' "$findings" | grep -qE "$expect"; then echo "ok: the check found /$expect/"; exit 0; fi
  echo "FAIL: the check found nothing matching /$expect/"; exit 1
fi
if [ -n "$findings" ]; then
  printf '%s\n' "$findings" | head -n 50
  echo "FAIL: floating point in $(printf '%s ' "${@##*/}")($(printf '%s\n' "$findings" | wc -l) findings)"
  exit 1
fi
echo "ok: no floating-point instruction or call in $(printf '%s ' "${@##*/}")"
