#!/usr/bin/env python3
"""Writes the vvp_qbin table of model/vvp.c to stdout.

vvp_qbin[q - VVP_Q_MIN], q = -453..452, is the histogram bin j (0..121) of
the integer vector (gx, gr) = (256, q): the largest j whose boundary test
gx cos b_j - gr sin b_j >= 0 holds, with the Q.44 boundary tables read from
model/vvp.c itself, so the table agrees with ge() by construction.
tests/test_vvp.c checks every bin the table gives against atan2 in long
double, independently of both.
"""
import os
import re

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'model', 'vvp.c')
NB, QMIN, QMAX = 121, -453, 452


def table(text, name):
    m = re.search(r'static const int64_t ' + name + r'\[VVP_NB \+ 1\] = \{(.*?)\};', text, re.S)
    return [int(x) for x in m.group(1).replace('LL', '').replace('\n', ' ').split(',') if x.strip()]


def main():
    text = open(SRC).read()
    c, s = table(text, 'vvp_bcos'), table(text, 'vvp_bsin')
    out = []
    for q in range(QMIN, QMAX + 1):
        out.append(max(j for j in range(NB + 1) if 256 * c[j] - q * s[j] >= 0 or j == 0))
    for i in range(0, len(out), 20):
        print('    ' + ', '.join(str(x) for x in out[i:i + 20]) + ',')


if __name__ == '__main__':
    main()
