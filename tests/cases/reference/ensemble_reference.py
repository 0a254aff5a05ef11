#!/usr/bin/python3
# The reference values of tests/cases/stats/test_ensemble.cc, computed
# independently with SciPy (Debian python3-scipy 1.10.1):
#   /usr/bin/python3 tests/cases/reference/ensemble_reference.py
import numpy as np
from scipy import stats


def summary(v):
    m = v.mean()
    s = v.std(ddof=1)
    h = stats.t.ppf(0.975, len(v) - 1) * s / np.sqrt(len(v))
    return m, s, m - h, m + h


def show(name, values):
    print(name, ", ".join("%.17g" % a for a in values))


x = np.array([1.2, 0.9, 1.5, 1.1, 1.3])
r = np.array([1.0, 0.8, 1.4, 1.15, 1.1])
show("x: mean, std, ci95", summary(x))
show("x - r: mean, std, ci95", summary(x - r))
show("paired t-test p", [stats.ttest_rel(x, r).pvalue])
rb = x / r - 1
show("x/r - 1: mean, std, ci95", summary(rb))
s = rb.std(ddof=1)
n = 2
while not (stats.t.ppf(0.975, n - 1) * s / np.sqrt(n) < 0.01):
    n += 1
print("replicates to resolve 1 %:", n)
show("t(0.975; 1, 4, 30)", [stats.t.ppf(0.975, k) for k in (1, 4, 30)])
# a small bias, resolved and below 1 %
y = r * 1.005 + np.array([0.001, -0.001, 0.0005, 0.0, -0.0005])
show("y", y)
show("y/r - 1: mean, std, ci95", summary(y / r - 1))
show("paired t-test p (y, r)", [stats.ttest_rel(y, r).pvalue])
