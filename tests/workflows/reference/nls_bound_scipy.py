#!/usr/bin/env python3
"""Reference for tests/prob/test_force_fit.cpp, "nls puts a on its bound 0 ...".

Forces: the n = 3000 quantile sample f_i = F^-1((i - 0.5) / n) of a gamma distribution with
shape k and rate r (g with a = 0, b = k - 1, c = r); deterministic, no random numbers.
Histogram as prob::fit_force_pdf with fit_quantile = 0.99: upper edge = numpy.quantile(f, 0.99)
(type 7), ceil(2 m^(1/3)) equal-width bins on [0, upper] (m = forces <= upper), density =
count / (n * width). Least squares of g against it, unconstrained (curve_fit 'lm') and with
a >= 0 (curve_fit 'trf' with bounds). Run: python3 nls_bound_scipy.py  (scipy 1.10.1, numpy 1.24.2)
"""
import numpy as np
from scipy import optimize, stats

k, r, n = 0.7, 0.8, 3000
f = stats.gamma.ppf((np.arange(1, n + 1) - 0.5) / n, k, scale=1.0 / r)
upper = np.quantile(f, 0.99)
kept = f[f <= upper]
bins = max(5, int(np.ceil(2.0 * len(kept) ** (1.0 / 3.0))))
count, edges = np.histogram(kept, bins=bins, range=(0.0, upper))
width = edges[1] - edges[0]
x = 0.5 * (edges[1:] + edges[:-1])
y = count / (n * width)


def g(t, a, b, c, d):
    return np.exp(b * np.log(t + a) - c * t - d)


def g0(t, b, c, d):
    return g(t, 0.0, b, c, d)


p, _ = optimize.curve_fit(g, x, y, p0=[0.1, k - 1, r, 0.0], method="lm", maxfev=100000,
                          xtol=1e-14, ftol=1e-14)
print("upper", repr(upper), "bins", bins, "binned", len(kept))
print("unconstrained a b c d", *map(repr, p))
q, cov = optimize.curve_fit(g0, x, y, p0=p[1:], method="lm", maxfev=100000, xtol=1e-14, ftol=1e-14)
sse = float(((g0(x, *q) - y) ** 2).sum())
print("a=0: b c d", *map(repr, q))
print("a=0: se b c d", *map(repr, np.sqrt(np.diag(cov))))
print("a=0: sse", repr(sse), "r2", repr(1 - sse / float(((y - y.mean()) ** 2).sum())))
pb, _ = optimize.curve_fit(g, x, y, p0=[0.1, k - 1, r, 0.0], method="trf",
                           bounds=([0.0, -1.0, 0.0, -np.inf], [np.inf, np.inf, np.inf, np.inf]),
                           xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=100000)
print("bounded trf a b c d", *map(repr, pb), "sse", repr(float(((g(x, *pb) - y) ** 2).sum())))
