#!/usr/bin/env python3
"""embedded/tools/arena_fit.py - the arena bound of embedded/README.md from
the queries of embedded/tools/arena_table.c (make arena-table):

    python3 embedded/tools/arena_fit.py build/embedded/arena-m7.txt ...

For each file and column (default, small, fact) it fits, by least squares
over every measured problem,
    bytes ~ c0 + cV V + cVV V^2 + cN N + cO O      (V views, N tracks, O observations)
rounds the coefficients up to whole bytes, then raises c0 until the formula
is at or above every measured query (an upper bound on the grid), and
prints the formula with its largest overestimate.  Plain Python, no numpy.
"""
import math
import sys


def solve(A, b):
    n = len(b)
    M = [row[:] + [b[i]] for i, row in enumerate(A)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(n):
            if r != c and M[c][c] != 0:
                f = M[r][c] / M[c][c]
                for k in range(c, n + 1):
                    M[r][k] -= f * M[c][k]
    return [M[i][n] / M[i][i] for i in range(n)]


def fit(rows):
    X = [[1.0, v, v * v, n, o] for v, n, o, _ in rows]
    y = [float(b) for *_, b in rows]
    k = len(X[0])
    A = [[sum(x[i] * x[j] for x in X) for j in range(k)] for i in range(k)]
    r = [sum(x[i] * yy for x, yy in zip(X, y)) for i in range(k)]
    c = [math.ceil(v) for v in solve(A, r)]
    pred = lambda v, n, o: c[0] + c[1] * v + c[2] * v * v + c[3] * n + c[4] * o
    c[0] += max(0, max(b - pred(v, n, o) for v, n, o, b in rows))
    over = max((c[0] + c[1] * v + c[2] * v * v + c[3] * n + c[4] * o - b) / b for v, n, o, b in rows)
    return c, over


for path in sys.argv[1:]:
    head = open(path).readline().strip()
    data = [l.split()[1:] for l in open(path) if l.startswith("arena ") and len(l.split()) == 7]
    data = [[int(x) for x in d] for d in data]
    for col, name in ((3, "default"), (4, "small-RAM"), (5, "factorization")):
        rows = [(d[0], d[1], d[2], d[col]) for d in data if d[col] > 0]
        if not rows:
            continue
        c, over = fit(rows)
        print("%s [%s] %s: bytes <= %d + %d V + %d V^2 + %d N + %d O   (%d problems, largest overestimate %.0f%%)"
              % (path, head, name, c[0], c[1], c[2], c[3], c[4], len(rows), 100 * over))
