#!/usr/bin/env python3
"""SciPy's BDF on buckle's Kirchhoff discretisation: the comparison of issue 16, and an
independent check of the Rust solver.

Run (from the repository root):

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install scipy numpy
    time /tmp/venv/bin/python benches/scipy/kirchhoff_bdf.py            # the 30-Γ library
    /tmp/venv/bin/python benches/scipy/kirchhoff_bdf.py --fixture tests/data/kirchhoff_scipy.json

and compare with `time target/release/buckle run kirchhoff_sweep --force kirchhoff_sweep`.

What it does (the same discretisation as src/theory/kirchhoff/grid.rs, Methods "Numerics and
fitting" of the paper): n = 64 segments, φ at the midpoints s_i = (i − ½)/n, the implicit force
balance G(φ) φ_t = D²φ − Γ T(φ) with G_ij = h min(1−s_i, 1−s_j) cos(φ_i − φ_j), mirror ghosts
for φ_s = 0, the tail integral by midpoint cells plus a linearly interpolated half cell. The
right-hand side here is written from that definition, *densely* (G assembled and solved with
LAPACK), not from the Rust O(n) rotated-frame algorithm, so that it checks it. The 30 Γ are the
workflow's library: Γ − Γc geometric from 0.05Γc to (9³ − 1)Γc. Each run starts from the most
unstable linear mode (numpy's dense eigen-decomposition of the same linearised operator) at
head angle 1e-3 and stops when the head angle (9φ₁ − φ₂)/8 reaches 90° (a terminal event);
`solve_ivp(method="BDF")` with rtol = 3e-3 (buckle's default tolerance) and atol = 3e-6 (the
tolerance times the initial amplitude, since buckle's test is relative to the state's norm),
SciPy's own finite-difference Jacobian. It prints the wall time of the 30 integrations, and of
the whole script.

`--fixture PATH` writes the check data for the Rust test `scipy_fixture_agrees`
(src/theory/kirchhoff/run.rs): the right-hand side at a fixed bent state for Γ = 100 and
5000, the linear growth rate λ(Γ) at those Γ, and t₉₀ (time to 90°, units t₀ = L⁴η/B) from
BDF at tight tolerance (rtol = 1e-8, atol = 1e-11) for Γ = 100 and 1000.
"""

import argparse
import json
import math
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import lu_factor, lu_solve

N = 64
# Γc: the first root of the hypergeometric condition (Methods, "Critical length"), as
# buckle's theory::critical_gamma computes it (its tests check it against the paper's 30.5722).
CRITICAL_GAMMA = 30.572185277641672


class Discretisation:
    def __init__(self, n, gamma):
        self.n, self.gamma, self.h = n, gamma, 1.0 / n
        s = (np.arange(n) + 0.5) * self.h
        u = 1.0 - s
        self.w = self.h * np.minimum.outer(u, u)  # h·min(u_i, u_j)
        # Tail quadrature: ∫_{s_i}^1 g ≈ h Σ_{j>i} g_j + (h/8)(3g_i + g_{i+1}), g_{n+1} = g_n.
        q = np.zeros((n, n))
        for i in range(n):
            q[i, i + 1:] = self.h
            if i + 1 < n:
                q[i, i] += 3 * self.h / 8
                q[i, i + 1] += self.h / 8
            else:
                q[i, i] += self.h / 2
        self.q = q
        d2 = np.diag(-2.0 * np.ones(n)) + np.diag(np.ones(n - 1), 1) + np.diag(np.ones(n - 1), -1)
        d2[0, 0] = d2[-1, -1] = -1.0  # mirror ghosts, φ_s = 0
        self.d2 = d2 / self.h**2

    def residual(self, phi):
        """r = D²φ − Γ T(φ), T_i = Σ_j Q_ij sin(φ_j − φ_i)."""
        t = np.sum(self.q * np.sin(phi[None, :] - phi[:, None]), axis=1)
        return self.d2 @ phi - self.gamma * t

    def rhs(self, _t, phi):
        g = self.w * np.cos(phi[:, None] - phi[None, :])
        return np.linalg.solve(g, self.residual(phi))

    def linear_operator(self):
        """φ_t = M φ about φ = 0: M = (hW)⁻¹ (D² − Γ T_lin), T_lin = Q − diag(Q·1)."""
        a = self.d2 - self.gamma * (self.q - np.diag(self.q.sum(axis=1)))
        return np.linalg.solve(self.w, a)

    def head_angle(self, phi):
        return (9.0 * phi[0] - phi[1]) / 8.0


def linear_mode(d):
    """Most unstable non-trivial mode, normalised to head angle 1 (rigid rotation removed by
    the reduced operator on curvatures, as in stability.rs)."""
    m = d.linear_operator()
    n = d.n
    dm = np.zeros((n - 1, n))
    dm[np.arange(n - 1), np.arange(n - 1)] = -1.0
    dm[np.arange(n - 1), np.arange(1, n)] = 1.0
    e = np.tril(np.ones((n, n - 1)), -1)
    r = dm @ m @ e
    vals, vecs = np.linalg.eig(r)
    k = int(np.argmax(vals.real))
    lam = vals[k].real
    psi = vecs[:, k].real
    v = e @ psi
    v = v + np.mean(m @ v - lam * v) / lam
    return lam, v / d.head_angle(v)


def buckle(gamma, rtol, atol, n=N, initial=1e-3, final=math.pi / 2):
    d = Discretisation(n, gamma)
    lam, mode = linear_mode(d)
    y0 = initial * mode

    def reached(_t, y):
        return d.head_angle(y) - final

    reached.terminal = True
    reached.direction = 1
    sol = solve_ivp(d.rhs, (0.0, 1e4 / max(abs(lam), 1.0)), y0, method="BDF", rtol=rtol,
                    atol=atol, events=reached, dense_output=True)
    if sol.status != 1:
        raise RuntimeError(f"Γ = {gamma}: BDF ended without reaching 90° ({sol.message})")
    t90 = float(sol.t_events[0][0])
    snapshots = sol.sol(np.linspace(0.0, t90, 64))
    return t90, snapshots, sol.nfev


def library_gammas(count=30, first=1.05, ratio=9.0):
    lo, hi = (first - 1.0) * CRITICAL_GAMMA, (ratio**3 - 1.0) * CRITICAL_GAMMA
    return [CRITICAL_GAMMA + lo * (hi / lo) ** (k / (count - 1)) for k in range(count)]


def bent_state(n):
    s = (np.arange(n) + 0.5) / n
    return 1.3 * np.sin(3.0 * s) + 0.4 * s


def fixture(path):
    out = {"n": N, "state": "phi_i = 1.3 sin(3 s_i) + 0.4 s_i", "rhs": [], "growth_rate": [],
           "t90": []}
    phi = bent_state(N)
    for gamma in (100.0, 5000.0):
        d = Discretisation(N, gamma)
        out["rhs"].append({"gamma": gamma, "phi_t": d.rhs(0.0, phi).tolist()})
        out["growth_rate"].append({"gamma": gamma, "lambda": linear_mode(d)[0]})
    for gamma in (100.0, 1000.0):
        t90, _, nfev = buckle(gamma, rtol=1e-8, atol=1e-11)
        out["t90"].append({"gamma": gamma, "t90_t0": t90, "rtol": 1e-8, "atol": 1e-11,
                           "rhs_evaluations": int(nfev)})
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(f"wrote {path}")


def main():
    start = time.perf_counter()
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fixture", help="write the Rust test's check data to this JSON file")
    args = ap.parse_args()
    if args.fixture:
        fixture(args.fixture)
        return
    t0 = time.perf_counter()
    total_fev = 0
    for gamma in library_gammas():
        t90, _, nfev = buckle(gamma, rtol=3e-3, atol=3e-6)
        total_fev += nfev
    compute = time.perf_counter() - t0
    print(f"SciPy BDF, n = {N}, 30 Γ to 90°: {compute:.3f} s compute "
          f"({total_fev} right-hand sides), {time.perf_counter() - start:.3f} s script")


if __name__ == "__main__":
    main()
