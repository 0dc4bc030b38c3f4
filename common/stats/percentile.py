#!/usr/bin/env python3
"""The project's one percentile rule, Python twin of common/stats/percentile.hpp.

Nearest rank: among n sorted samples the p-percentile is the ceil(p n)-th (1-based),
clamped to [1, n]; p <= 0 (or NaN) gives the minimum, p >= 1 the maximum. Same double
arithmetic as the C++ percentile_index, checked against it by stats_test
(common/stats/test/percentile_test.cpp), which runs this file as a filter:
each stdin line "p v1 v2 ..." is answered by one line, the percentile in repr().

Scripts import it with
    sys.path.insert(0, os.path.join(REPO, "common", "stats")); import percentile
"""
import math
import sys


def percentile_index(n, p):
    """0-based index of the p-percentile among n sorted samples (0 when n == 0)."""
    if n == 0 or not (p > 0.0):
        return 0
    if p >= 1.0:
        return n - 1
    k = math.ceil(p * float(n))
    return 0 if k == 0 else min(k, n) - 1


def percentile_of_sorted(values, p, empty=None):
    """The p-percentile of an ascending list; `empty` when it is empty."""
    if not values:
        return empty
    return values[percentile_index(len(values), p)]


def percentile(values, p, empty=None):
    """The p-percentile of any iterable of numbers; `empty` when it is empty."""
    return percentile_of_sorted(sorted(values), p, empty)


def main():
    for line in sys.stdin:
        tok = line.split()
        if not tok:
            continue
        print(repr(percentile([float(t) for t in tok[1:]], float(tok[0]), float("nan"))))


if __name__ == "__main__":
    main()
