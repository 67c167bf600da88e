#!/usr/bin/env python
"""Fit the rational arctan of the Polach kernel (``ATAN_P``, ``ATAN_Q`` in generate_kernels.py).

On the reduced range |x| <= tan(pi/8) the kernel writes arctan x = x (1 + w P(w) / Q(w)),
w = x^2, P and Q of degree 3, Q(0) = 1. Here P/Q is fitted to (arctan x - x) / x^3 by
linear least squares weighted by the relative error of arctan, reweighted by 1/Q (Loeb's
iteration, 30 times), in the scaled variable w / tan(pi/8)^2 (better conditioned), then scaled
back. Prints the coefficients and the largest relative error of arctan on the range (5.1e-16).
The coefficients are one of many sets with that error: another iteration count or LAPACK driver
moves them by ~1e-6, so tests pin the error, not the digits.
Usage::

    python scripts/fit_atan_rational.py [--degrees 3 3]
"""

from __future__ import annotations

import argparse
import math

import numpy as np


def cubic_remainder(x: np.ndarray) -> np.ndarray:
    """(arctan x - x) / x^3, by its series below 0.02 (where the difference cancels)."""
    out = np.empty_like(x)
    small = x < 0.02
    w = x[small] ** 2
    out[small] = sum((-1) ** k * w ** (k - 1) / (2 * k + 1) for k in range(1, 14))
    xs = x[~small]
    out[~small] = (np.arctan(xs) - xs) / xs**3
    return out


def fit(p: int = 3, q: int = 3, n: int = 6000, iterations: int = 30):
    xmax = math.tan(math.pi / 8)
    wmax = xmax**2
    x = xmax * np.sin(np.linspace(1e-6, np.pi / 2, n))  # denser near the end of the range
    w = x * x
    s = w / wmax
    f = cubic_remainder(x)
    weight = w / (np.arctan(x) / x)  # d(relative error of arctan) / d(error of P/Q)
    Q = np.ones(n)
    for _ in range(iterations):
        A = np.hstack([np.vander(s, p + 1, increasing=True), -f[:, None] * np.vander(s, q + 1, increasing=True)[:, 1:]])
        W = weight / Q
        c, *_ = np.linalg.lstsq(A * W[:, None], f * W, rcond=None)
        P = np.polyval(c[:p + 1][::-1], s)
        Q = np.polyval(np.r_[c[p + 1:][::-1], 1.0], s)
    err = np.max(np.abs(weight * (P / Q - f)))
    a = c[:p + 1] / wmax ** np.arange(p + 1)
    b = c[p + 1:] / wmax ** np.arange(1, q + 1)
    return a, b, err


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--degrees", type=int, nargs=2, default=(3, 3), metavar=("P", "Q"))
    args = ap.parse_args(argv)
    a, b, err = fit(*args.degrees)
    print("ATAN_P =", tuple(float(v) for v in a))
    print("ATAN_Q[1:] =", tuple(float(v) for v in b))
    print(f"largest relative error of arctan on |x| <= tan(pi/8): {err:.2e}")


if __name__ == "__main__":
    main()
