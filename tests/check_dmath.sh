#!/usr/bin/env bash
# The synthetic world and the statistics call no transcendental function of
# glibc's libm, whose FMA variants give other last bits on other CPUs
# (host_sim/sim/dmath.h, docs/scene.md "Determinism"): every sin, cos, tan,
# asin, acos, atan, atan2, exp, log, log1p, tanh, pow, ... there is dm_*'s or
# SLEEF's. Comments and strings are not code; a self-test checks that a
# made-up call is caught.
set -u
cd "$(dirname "$0")/.."
. tests/lib.sh
FUNCS='sin|cos|tan|asin|acos|atan|atan2|exp|expm1|exp2|log|log1p|log2|log10|pow|sinh|cosh|tanh|asinh|acosh|atanh|cbrt|hypot|erf|erfc|lgamma|tgamma|sincos|sinf|cosf|tanf|expf|logf|powf|atan2f'
# code only: drop /* */ and // comments and string literals, then look for a
# call not preceded by an identifier character, '.' or '>'
scan() {
    /usr/bin/env python3 - "$FUNCS" "$@" <<'PY'
import re, sys
funcs = sys.argv[1]
pat = re.compile(r'(?<![A-Za-z0-9_.>])(' + funcs + r')\s*\(')
bad = 0
for p in sys.argv[2:]:
    s = open(p).read()
    s = re.sub(r'/\*.*?\*/', lambda m: '\n' * m.group(0).count('\n'), s, flags=re.S)
    s = re.sub(r'//[^\n]*', '', s)
    s = re.sub(r'"(\\.|[^"\\\n])*"', '""', s)
    for n, line in enumerate(s.split('\n'), 1):
        m = pat.search(line)
        if m:
            print('%s:%d: %s(' % (p, n, m.group(1)))
            bad += 1
sys.exit(1 if bad else 0)
PY
}
files=(host_sim/sim/*.c host_sim/sim/*.h host_sim/stats/*.c host_sim/stats/*.h host_sim/tools/ridegen.c host_sim/tools/synthride.c)
if out=$(scan "${files[@]}"); then ok; else bad "libm calls in the synthetic world: $out"; fi
printf 'static double f(double x) { /* sin(x) */ return 2 * cos(x) + dm_sin(x); }\n' >"$tmp/t.c"
if out=$(scan "$tmp/t.c"); then bad "self-test: a made-up cos() call not caught"; else
    [ "$out" = "$tmp/t.c:1: cos(" ] && ok || bad "self-test: $out"; fi
finish check_dmath
