#!/usr/bin/env python3
"""Independent reference values for tests/cases/stats/test_weibull.cc.

Pure Python (standard library only), written separately from the C++ code:
ordinary least squares of ln ln(1/S) on ln s (mean-rank plotting position),
maximum likelihood by bisection on the score equation (not Newton), the
Kolmogorov-Smirnov statistic, and the exact KS distribution with the
Marsaglia-Tsang-Wang matrix evaluated in exact rational arithmetic
(fractions.Fraction), so no scaling or rounding is shared with the C++.

For more than 200 values the C++ uses the asymptotic law (Kolmogorov's limit
with Stephens' 1970 correction); here it is evaluated with the other series of
Kolmogorov's law (the Jacobi theta form), not the alternating one of the C++,
on a 20 000-value quasi-random sample that both sides build the same way.

Run: python3 tests/cases/reference/weibull_reference.py
"""
from fractions import Fraction
import math

# 30 strengths (MPa), drawn once from a Weibull law (sigma0 = 5, m = 2.5) with
# random.Random(2026).weibullvariate(5, 2.5) and rounded to 4 decimals.
SAMPLE = [
    2.1891, 4.3307, 4.3772, 6.5526, 2.055, 2.884, 4.8336, 4.6031, 5.9265,
    4.5585, 5.5726, 5.8196, 5.7046, 4.7576, 2.9805, 4.9035, 2.1222, 6.1779,
    4.0684, 6.162, 5.298, 5.2645, 2.8063, 3.0461, 8.6245, 7.3831, 6.0873,
    11.4727, 4.386, 1.815]

if __name__ == "__main__" and False:
    import random  # how SAMPLE was made (kept for the record)
    r = random.Random(2026)
    print([round(r.weibullvariate(5, 2.5), 4) for _ in range(30)])


def regression(s):
    s = sorted(s)
    n = len(s)
    x = [math.log(v) for v in s]
    y = [math.log(math.log(1.0 / (1.0 - (i + 1) / (n + 1.0)))) for i in range(n)]
    xm, ym = sum(x) / n, sum(y) / n
    b = sum((a - xm) * (c - ym) for a, c in zip(x, y)) / sum((a - xm) ** 2 for a in x)
    a = ym - b * xm
    return b, math.exp(-a / b)


def ml(s):
    n = len(s)
    ln = [math.log(v) for v in s]

    def g(m):
        w = [v ** m for v in s]
        return sum(wi * li for wi, li in zip(w, ln)) / sum(w) - 1.0 / m - sum(ln) / n

    lo, hi = 0.1, 50.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(mid) > 0:
            hi = mid
        else:
            lo = mid
    m = 0.5 * (lo + hi)
    return m, (sum(v ** m for v in s) / n) ** (1.0 / m)


def ks_d(s, sigma0, m):
    s = sorted(s)
    n = len(s)
    d = 0.0
    for i, v in enumerate(s):
        F = 1.0 - math.exp(-((v / sigma0) ** m))
        d = max(d, (i + 1) / n - F, F - i / n)
    return d


def ks_cdf_exact(n, d):
    """P(D_n < d), Marsaglia-Tsang-Wang matrix in exact rationals."""
    d = Fraction(d)
    k = int(n * d) + 1
    m = 2 * k - 1
    h = k - n * d
    H = [[Fraction(1) if i - j + 1 >= 0 else Fraction(0) for j in range(m)] for i in range(m)]
    for i in range(m):
        H[i][0] -= h ** (i + 1)
        H[m - 1][i] -= h ** (m - i)
    if 2 * h - 1 > 0:
        H[m - 1][0] += (2 * h - 1) ** m
    for i in range(m):
        for j in range(m):
            if i - j + 1 > 0:
                H[i][j] /= math.factorial(i - j + 1)

    def mul(A, B):
        return [[sum(A[i][t] * B[t][j] for t in range(m)) for j in range(m)] for i in range(m)]

    R = [[Fraction(int(i == j)) for j in range(m)] for i in range(m)]
    P, e = H, n
    while e:
        if e & 1:
            R = mul(R, P)
        P = mul(P, P)
        e >>= 1
    return float(R[k - 1][k - 1] * math.factorial(n) / Fraction(n) ** n)


def kolmogorov_theta(x):
    """K(x) = sqrt(2 pi)/x sum_k exp(-(2k-1)^2 pi^2 / (8 x^2)), all terms."""
    return math.sqrt(2 * math.pi) / x * sum(
        math.exp(-(2 * k - 1) ** 2 * math.pi ** 2 / (8 * x * x)) for k in range(1, 400))


def ks_p_stephens(n, d):
    """P(D_n >= d) ~ 1 - K((sqrt(n) + 0.12 + 0.11/sqrt(n)) d)."""
    return 1.0 - kolmogorov_theta((math.sqrt(n) + 0.12 + 0.11 / math.sqrt(n)) * d)


def ks_critical_stephens(n, alpha):
    lo, hi = 1e-6, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if ks_p_stephens(n, mid) > alpha:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def big_sample(n=20000):
    """u from the 64-bit LCG x <- 6364136223846793005 x + 1442695040888963407
    (mod 2^64, x_0 = 2026), u = (x >> 11) / 2^53;
    s = 5.33 (-ln(1-u))^(1/2.43) MPa (test_weibull.cc builds the same)."""
    out, x = [], 2026
    for _ in range(n):
        x = (6364136223846793005 * x + 1442695040888963407) % 2 ** 64
        u = (x >> 11) / 2.0 ** 53
        out.append(5.33 * (-math.log(1.0 - u)) ** (1.0 / 2.43))
    return out


if __name__ == "__main__":
    big = big_sample()
    m_b, s0_b = regression(big)
    d_b = ks_d(big, s0_b, m_b)
    print("20000 values: regression m = %.10g  sigma0 = %.10g" % (m_b, s0_b))
    print("  D = %.10g  p (Stephens) = %.10g" % (d_b, ks_p_stephens(20000, d_b)))
    for a in (0.20, 0.10, 0.05):
        print("  critical value alpha %.2f = %.10g" % (a, ks_critical_stephens(20000, a)))
    for x in (0.5, 1.0, 1.3581, 1.6276):
        print("K(%.4f) = %.12g" % (x, kolmogorov_theta(x)))

if __name__ == "__main__":
    m_r, s0_r = regression(SAMPLE)
    m_ml, s0_ml = ml(SAMPLE)
    d = ks_d(SAMPLE, s0_r, m_r)
    print("regression (mean rank): m = %.10g  sigma0 = %.10g" % (m_r, s0_r))
    print("maximum likelihood:     m = %.10g  sigma0 = %.10g" % (m_ml, s0_ml))
    print("KS D_30 vs regression fit = %.10g" % d)
    print("p = 1 - P(D_30 < D) = %.10g" % (1.0 - ks_cdf_exact(30, d)))
    for dd in (0.1903, 0.2176, 0.2417):
        print("P(D_30 >= %.4f) = %.10g" % (dd, 1.0 - ks_cdf_exact(30, dd)))
