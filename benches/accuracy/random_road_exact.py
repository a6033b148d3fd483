#!/usr/bin/env python3
"""The LQR's random-road figures in 50-digit arithmetic, against `sprung rms` (run by hand, not in CI).

For each case (LQR weights on the paper's vehicle, class C at 72 km/h) it takes the gain K that
`sprung lqr` prints and evaluates, independently of the crate's code, the stationary covariance of
the closed loop with the road filter and the ISO 2631-1 Wk filter (realised here section by section
in controllable canonical form from the standard's factors) by solving the Lyapunov equation in its
Kronecker form with mpmath at 50 digits. It prints each figure's relative error in `sprung rms`:
the error of the figures alone, since both use the same K.

    python3 benches/accuracy/random_road_exact.py [SPRUNG_BINARY]   (needs mpmath; ~8 s a case)
"""
import json
import subprocess
import sys
import tempfile

import mpmath as mp

mp.mp.dps = 50
SPRUNG = sys.argv[1] if len(sys.argv) > 1 else "target/release/sprung"
# The paper's vehicle (ms, mus, ks, bs, kus, bus) and the road: class C, 72 km/h.
MS, MUS, KS, BS, KUS, BUS = [mp.mpf(x) for x in (234, 43, 26000, 1544, 100000, 0)]
V = mp.mpf(72) / mp.mpf("3.6")
GD_C = mp.mpf("256e-6")
# (q, r): the paper's weights, and the trade-off map's ill-conditioned corner (q2 = 1e12).
CASES = [
    (["1e10", "1e8", "1", "1"], "1"),
    (["3324597.932270945", "1e12", "1", "1"], "1"),
    (["1e4", "1e12", "1", "1"], "1"),
    (["1e12", "1e12", "1", "1"], "1"),
    (["1e6", "1e4", "1e3", "1e2"], "1e-3"),
]


def wk_sections():
    """ISO 2631-1 Wk as four (b2, b1, b0; a1, a0) sections with monic denominators."""
    w = lambda f: 2 * mp.pi * mp.mpf(f)
    w1, w2, w3, w4, w5, w6 = w("0.4"), w(100), w("12.5"), w("12.5"), w("2.37"), w("3.35")
    q1, q4, q5, q6 = 1 / mp.sqrt(2), mp.mpf("0.63"), mp.mpf("0.91"), mp.mpf("0.91")
    return [
        ((1, 0, 0), (w1 / q1, w1 * w1)),  # Hh = s² / (s² + ω1/Q1 s + ω1²)
        ((0, 0, w2 * w2), (w2 / q1, w2 * w2)),  # Hl
        ((0, w4 * w4 / w3, w4 * w4), (w4 / q4, w4 * w4)),  # Ht
        # Hs = (1 + p/(Q5 ω5) + (p/ω5)²) / (1 + p/(Q6 ω6) + (p/ω6)²) · (ω5/ω6)²
        #    = (s² + ω5/Q5 s + ω5²) / (s² + ω6/Q6 s + ω6²)
        ((1, w5 / q5, w5 * w5), (w6 / q6, w6 * w6)),
    ]


def wk_state_space():
    """The cascade of the sections: x' = A x + b u, y = c x + d u."""
    a, b, c, d = mp.zeros(0, 0), [], [], mp.mpf(1)
    for (b2, b1, b0), (a1, a0) in wk_sections():
        # This section: z' = [[0, 1], [−a0, −a1]] z + [0, 1] v, y = [b0 − b2 a0, b1 − b2 a1] z + b2 v,
        # driven by v = (previous output) = c x + d u.
        n = a.rows
        big = mp.zeros(n + 2, n + 2)
        for i in range(n):
            for j in range(n):
                big[i, j] = a[i, j]
        big[n, n + 1] = 1
        big[n + 1, n] = -a0
        big[n + 1, n + 1] = -a1
        for j in range(n):
            big[n + 1, j] = c[j]
        b = b + [0, 0]
        b[n + 1] = d
        sc = [b0 - b2 * a0, b1 - b2 * a1]
        c = [b2 * cj for cj in c] + sc
        d = b2 * d
        a = big
    return a, b, c, d


def exact(q, r, k):
    q = [mp.mpf(x) for x in q]
    r = mp.mpf(r)
    k = [mp.mpf(repr(x)) for x in k]
    a = mp.matrix([[0, 1, 0, -1], [-KS / MS, -BS / MS, 0, BS / MS], [0, 0, 0, 1],
                   [KS / MUS, BS / MUS, -KUS / MUS, -(BS + BUS) / MUS]])
    bf = [0, 1 / MS, 0, -1 / MUS]
    acl = mp.matrix(4, 4)
    for i in range(4):
        for j in range(4):
            acl[i, j] = a[i, j] - bf[i] * k[j]
    wc = 2 * mp.pi * mp.mpf("0.011") * V
    intensity = 2 * mp.pi ** 2 * GD_C * mp.mpf("0.1") ** 2 * V
    b_rate = [0, 0, -1, BUS / MUS]
    aw_, bw, cw, dw = wk_state_space()
    nw = aw_.rows
    n = 5 + nw
    # The state [x1..x4, zr, xw]: x' = Acl x + b_rate zr', zr' = −ωc zr + w, xw' = Aw xw + bw·(body accel).
    f = mp.zeros(n, n)
    for i in range(4):
        for j in range(4):
            f[i, j] = acl[i, j]
        f[i, 4] = -wc * b_rate[i]
    f[4, 4] = -wc
    accel = [acl[1, j] for j in range(4)] + [-wc * b_rate[1]]
    for i in range(nw):
        for j in range(nw):
            f[5 + i, 5 + j] = aw_[i, j]
        for j in range(5):
            f[5 + i, j] = bw[i] * accel[j]
    g = b_rate + [1] + [0] * nw
    # Kronecker form of F X + X Fᵀ + W g gᵀ = 0.
    m = mp.zeros(n * n, n * n)
    rhs = mp.zeros(n * n, 1)
    for i in range(n):
        for j in range(n):
            row = i + j * n
            rhs[row] = -intensity * g[i] * g[j]
            for kk in range(n):
                if f[i, kk] != 0:
                    m[row, kk + j * n] += f[i, kk]
                if f[j, kk] != 0:
                    m[row, i + kk * n] += f[j, kk]
    x = mp.lu_solve(m, rhs)
    X = lambda i, j: x[i + j * n]
    form = lambda u: sum(u[i] * X(i, j) * u[j] for i in range(n) for j in range(n)
                         if u[i] != 0 and u[j] != 0)
    unit = lambda i: [1 if j == i else 0 for j in range(n)]
    force_row = [-kj for kj in k] + [0] * (n - 4)
    aw_row = [dw * v for v in accel] + list(cw)
    var_force = form(force_row)
    return {
        "aw": mp.sqrt(form(aw_row)),
        "travel": mp.sqrt(X(0, 0)),
        "tyre_load": KUS * mp.sqrt(X(2, 2)) / ((MS + MUS) * mp.mpf("9.81")),
        "force": mp.sqrt(var_force),
        "lqr_cost": sum(q[i] * X(i, i) for i in range(4)) + r * var_force,
    }


def main():
    worst = {}
    for q, r in CASES:
        cfg = {"lqr": {"weighting": "state", "q": [float(v) for v in q], "r": float(r)},
               "road": {"class": "C", "speed_kmh": 72.0}}
        with tempfile.NamedTemporaryFile("w", suffix=".json") as fh:
            json.dump(cfg, fh)
            fh.flush()
            run = lambda cmd: json.loads(subprocess.check_output([SPRUNG, cmd, "--config", fh.name]))
            k = run("lqr")["k"]
            ours = run("rms")["lqr"]
        ref = exact(q, r, k)
        errors = {key: abs(mp.mpf(repr(ours[key])) - v) / abs(v) for key, v in ref.items()}
        for key, e in errors.items():
            worst[key] = max(worst.get(key, 0), e)
        print(f"q = {q}, r = {r}: " + ", ".join(f"{key} {mp.nstr(e, 2)}" for key, e in errors.items()))
    print("worst: " + ", ".join(f"{key} {mp.nstr(e, 2)}" for key, e in worst.items()))


if __name__ == "__main__":
    main()
