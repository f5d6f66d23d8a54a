"""The benchmark's run under SciPy's DOP853: the same equations (MODEL.md's momentum
form, free spring mode), written the way a scientist would in plain Python.

Reads JSON from stdin: {"params": {...}, "y0": [x, y, theta, r, p1, p2, p_r], "t_end", "rtol", "atol", "reps"};
params may hold "drag": {"linear": [c_w, c_1, c_2], "quadratic": [q_w, q_1, q_2]} (MODEL.md's drag
at the centroid, f = -(c_lin w + c_quad |w| w), entering p1' and p2' through J^T f).
Prints JSON: {"seconds": best wall time, "nfev": ..., "y": final state}.
"""
import json
import math
import sys
import time

from scipy.integrate import solve_ivp


def make_rhs(p):
    M, A, B, a, b, alpha, m, k, eps = (p[n] for n in ("M", "A", "B", "a", "b", "alpha", "m", "k", "eps"))
    i_c = M * (A * A + B * B) / 4
    m_a, m_b = eps * M * B / A, eps * M * A / B
    j_f = eps * M * (A * A - B * B) ** 2 / (8 * A * B)
    d1, d2, d3 = i_c + j_f, M + m_a, M + m_b
    s, c = math.sin(alpha), math.cos(alpha)
    # J^T D J with J = [[1, 0, 0], [-b, c, -s], [a, s, c]]
    b11 = d1 + d2 * b * b + d3 * a * a
    b12 = -d2 * b * c + d3 * a * s
    b13 = d2 * b * s + d3 * a * c
    b22 = d2 * c * c + d3 * s * s
    b23 = (d3 - d2) * s * c
    drag = p.get("drag", {})
    cl = drag.get("linear", [0.0, 0.0, 0.0])
    cq = drag.get("quadratic", [0.0, 0.0, 0.0])
    has_drag = any(cl) or any(cq)

    def rhs(t, y):
        x, yy, th, r, p1, p2, pr = y
        i11 = b11 + m * r * r
        i13 = b13 + m * r
        q2 = p2 - pr
        det = i11 * b22 - b12 * b12
        w = (b22 * p1 - b12 * q2) / det
        u = (i11 * q2 - b12 * p1) / det
        p3 = i13 * w + b23 * u
        dp1, dp2 = -p3 * u, p3 * w
        if has_drag:
            tw = (w, -b * w + c * u, a * w + s * u)
            f = [-(cl[i] * tw[i] + cq[i] * abs(tw[i]) * tw[i]) for i in range(3)]
            dp1 += f[0] - b * f[1] + a * f[2]
            dp2 += c * f[1] + s * f[2]
        return [u * math.cos(th), u * math.sin(th), w, pr / m - u, dp1, dp2, m * r * w * w - k * r]

    return rhs


def main():
    job = json.load(sys.stdin)
    rhs = make_rhs(job["params"])
    best, sol = math.inf, None
    for _ in range(job.get("reps", 3)):
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, job["t_end"]), job["y0"], method="DOP853", rtol=job["rtol"], atol=job["atol"])
        best = min(best, time.perf_counter() - t0)
    print(json.dumps({"seconds": best, "nfev": int(sol.nfev), "y": [float(v) for v in sol.y[:, -1]], "status": int(sol.status)}))


if __name__ == "__main__":
    main()
