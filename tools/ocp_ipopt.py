#!/usr/bin/env python3
"""The leanest bike-rider optimal-control problem solved by CasADi + IPOPT.

Reads a problem dump written by the Rust side (`leanest estimate gps
--dump-problem FILE.json`, or `leanest bench ocp`, format
`leanest-ocp-problem/1`, see crates/leanest-track/src/ocp/dump.rs) and
states the SAME discretised problem as an NLP:

    min  sum_{k<N} stage(x_k, u_k) + w_T (phi_N^2 + phi_dot_N^2)
    s.t. x_{k+1} = RK4(x_k, u_k)   (road at the interval's start, middle, end)
         x_0 fixed

with the states x = (n, alpha, v, phi, phi_dot, delta_n, W_n), controls
u = (u_delta, u_W), the dynamics dx/ds = x_dot / s_dot of model.rs, the
stage cost of cost.rs (dt = h / s_dot at the interval's start, the
exterior quadratic penalties rho h (z)+^2 of the bounds, the no-pedalling
cap and the acceleration limits), the reference speed max(v_gps, 2
min_speed) and the terminal cost. The model's domain (v >= min_speed,
cos(alpha) > 0.1, 1 - n k > 0.05), where the Rust solver's trial steps
stop, is stated as simple bounds; they are inactive at a solution.

IPOPT uses the exact Hessian of the Lagrangian from CasADi. By default
(`--formulation slack`) each exterior penalty rho h (z)+^2 is handed to it
in its smooth, equivalent form: a slack s >= 0 with s >= z (both signs for
the |.| terms) costing rho h s^2, whose minimum over s is the penalty.
`--formulation penalty` passes the max() terms as written. The drive
power's change of scale at W_n = 0 (power_max above, brake_power_max
below) is blended over the first `brake_engage` of the brake range
(model.rs drive; twice differentiable).

    python3 tools/ocp_ipopt.py DUMP.json --check      # cost at the Rust solution
    python3 tools/ocp_ipopt.py DUMP.json -o OUT.json  # solve (warm and cold)
    python3 tools/ocp_ipopt.py DUMP.json -o OUT.json --starts rust \
        --mu-init 1e-9 --bound-push 1e-10               # is our solution a minimum?

`--max-wall-time S` bounds each start (IPOPT's status is then
Maximum_WallTime_Exceeded, with its last iterate). Started at a solution
(`--starts rust`), IPOPT's default bound_push 1e-2 moves every penalty
slack, which starts on its bound, by up to 1e-2, and its default initial
barrier 0.1 pushes the iterate too: enough to leave for a neighbouring
minimum. `--mu-init 1e-9 --bound-push 1e-10` keep the start.

`--check` evaluates the NLP's own objective and dynamics at the Rust
solution and exits 1 unless the cost equals the Rust cost to 1e-9
relative and the dynamics hold to 1e-9. Solving writes, per problem, the
check, and per start (warm: the Rust solver's warm start; cold: on the
path at the reference speed, upright, no steering, no power, zero
controls) IPOPT's status, iterations, cost, the solution and the times:
`solve_s` is the wall time of the IPOPT call alone, `setup_s` the
building of the NLP and the solver (shared by the starts), `total_s`
their sum.
"""

import argparse
import json
import math
import sys
import time

import casadi as ca

NX, NU = 7, 2
N_, ALPHA, V, PHI, PHI_DOT, DELTA, POWER = range(7)
FORMAT = "leanest-ocp-problem/1"


def drive(w, p):
    """model.rs drive: the drive power D(W_n), slope power_max when
    pedalling, brake_power_max past the first brake_engage of the brake
    range, a C2 blend (smoothstep in the slope) between. One formula:
    D = a w - (b - a) e (z^3 - z^4 / 2) + (b - a) min(w + e, 0),
    z = clamp(-w / e, 0, 1), which is each of model.rs's three branches."""
    a, b = p["power_max"], p["brake_power_max"]
    e = p.get("brake_engage", 0.02)  # params.rs default (serde fills it in too)
    if e <= 0:
        return w * ca.if_else(w >= 0, a, b)
    z = ca.fmin(ca.fmax(-w / e, 0), 1)
    return a * w - (b - a) * e * (z**3 - 0.5 * z**4) + (b - a) * ca.fmin(w + e, 0)


def acc_long(x, slope, p):
    """v_dot, model.rs acc_long."""
    v = x[V]
    m = p["mass"]
    force = drive(x[POWER], p)
    return (
        force / v
        - m * p["gravity"] * (p["rolling_resistance"] * ca.cos(slope) + ca.sin(slope))
        - p["drag"] * v * v
    ) / m


def rhs(x, u, k, slope, p):
    """dx/ds, model.rs rhs_sc."""
    n, a, v, phi, phid, dn = x[N_], x[ALPHA], x[V], x[PHI], x[PHI_DOT], x[DELTA]
    cd = p["steer_max"] / p["wheelbase"]
    cr = p["mass"] * p["cog_height"] / p["roll_inertia"]
    inv = (1 - n * k) / (v * ca.cos(a))
    return ca.vertcat(
        v * ca.sin(a) * inv,
        v * dn * cd * inv - k,
        acc_long(x, slope, p) * inv,
        phid * inv,
        cr * (p["gravity"] * phi - v * v * dn * cd) * inv,
        u[0] * inv,
        u[1] * inv,
    )


def rk4(x, u, k0, k1, b0, b1, h, p):
    """integrate.rs step: classical RK4, the middle road the ends' mean."""
    km, bm = 0.5 * (k0 + k1), 0.5 * (b0 + b1)
    f1 = rhs(x, u, k0, b0, p)
    f2 = rhs(x + 0.5 * h * f1, u, km, bm, p)
    f3 = rhs(x + 0.5 * h * f2, u, km, bm, p)
    f4 = rhs(x + h * f3, u, k1, b1, p)
    return x + h / 6.0 * (f1 + 2 * f2 + 2 * f3 + f4)


def power_cap(phi, p):
    """model.rs power_cap: 1 below roll - width, 0 above roll, C1 step."""
    wd = p["no_pedal_width"]
    z = (ca.fabs(phi) - (p["no_pedal_roll"] - wd)) / wd
    z = ca.fmin(ca.fmax(z, 0), 1)
    return 1 - z * z * (3 - 2 * z)


def plus2(z):
    zp = ca.fmax(z, 0)
    return zp * zp


def stage_cost(x, u, k, slope, vref, h, p):
    """cost.rs stage: running cost times dt = h / s_dot, plus penalties."""
    w = p["weights"]
    n, a, v, phi, dn, pw = x[N_], x[ALPHA], x[V], x[PHI], x[DELTA], x[POWER]
    sd = v * ca.cos(a) / (1 - n * k)
    dt = h / sd
    steer_scale = w["steer_rate"] * p["steer_rate_max"] / p["steer_max"]
    power_scale = w["power_rate"] * p["power_rate_max"] / p["power_max"]
    run = (
        ((v - vref) / w["speed"]) ** 2
        + (n / w["lateral"]) ** 2
        + (u[0] / steer_scale) ** 2
        + (u[1] / power_scale) ** 2
    )
    if w["time"] > 0:
        run = run + w["time"]
    ay = v * v * dn * p["steer_max"] / p["wheelbase"]
    ax = acc_long(x, slope, p)
    pen = (
        plus2(ca.fabs(dn) - 1)
        + plus2(ca.fabs(pw) - 1)
        + plus2(pw - power_cap(phi, p))
        + plus2(ca.fabs(ay) / p["acc_lat_max"] - 1)
        + plus2(ca.fabs(ax) / p["acc_long_max"] - 1)
    )
    return dt * run + w["penalty"] * h * pen


def running_cost(x, u, k, vref, h, p):
    """The stage cost without its penalties (dt times the running terms)."""
    w = p["weights"]
    n, a, v = x[N_], x[ALPHA], x[V]
    dt = h / (v * ca.cos(a) / (1 - n * k))
    steer_scale = w["steer_rate"] * p["steer_rate_max"] / p["steer_max"]
    power_scale = w["power_rate"] * p["power_rate_max"] / p["power_max"]
    run = (
        ((v - vref) / w["speed"]) ** 2
        + (n / w["lateral"]) ** 2
        + (u[0] / steer_scale) ** 2
        + (u[1] / power_scale) ** 2
    )
    if w["time"] > 0:
        run = run + w["time"]
    return dt * run


def penalty_pieces(x, slope, p):
    """The penalties as (term, z): term j costs rho h max(0, z over its pieces)^2."""
    dn, pw, phi, v = x[DELTA], x[POWER], x[PHI], x[V]
    ay = v * v * dn * p["steer_max"] / p["wheelbase"]
    ax = acc_long(x, slope, p)
    return [
        (0, dn - 1),
        (0, -dn - 1),
        (1, pw - 1),
        (1, -pw - 1),
        (2, pw - power_cap(phi, p)),
        (3, ay / p["acc_lat_max"] - 1),
        (3, -ay / p["acc_lat_max"] - 1),
        (4, ax / p["acc_long_max"] - 1),
        (4, -ax / p["acc_long_max"] - 1),
    ]


N_PEN = 5


def terminal_cost(x, p):
    wt = p["weights"]["terminal_roll"]
    return wt * (x[PHI] ** 2 + x[PHI_DOT] ** 2)


class Nlp:
    """The discretised problem of one dump as CasADi functions."""

    def __init__(self, prob, expand=True, slack=True):
        t0 = time.perf_counter()
        self.prob = prob
        p = dict(prob["params"])
        self.p = p
        h = float(prob["mesh"])
        kap = [float(c) for c in prob["curvature"]]
        slope = [float(b) for b in prob["slope"]]
        vref = [float(v) for v in prob["speed_ref"]]
        self.nk = nk = len(kap) - 1
        self.x0 = [float(v) for v in prob["x0"]]

        x = ca.SX.sym("x", NX)
        u = ca.SX.sym("u", NU)
        k0, k1, b0, b1, vr = (ca.SX.sym(s) for s in ("k0", "k1", "b0", "b1", "vr"))
        step = ca.Function("step", [x, u, k0, k1, b0, b1], [rk4(x, u, k0, k1, b0, b1, h, p)])
        stage = ca.Function("stage", [x, u, k0, b0, vr], [stage_cost(x, u, k0, b0, vr, h, p)])
        term = ca.Function("term", [x], [terminal_cost(x, p)])
        self.step_map = step.map(nk)
        self.stage_map = stage.map(nk)
        self.term = term

        row = lambda v: ca.DM(v).T  # noqa: E731
        self.K0, self.K1 = row(kap[:-1]), row(kap[1:])
        self.B0, self.B1 = row(slope[:-1]), row(slope[1:])
        self.VR = row(vref[:-1])

        X = ca.MX.sym("X", NX, nk + 1)
        U = ca.MX.sym("U", NU, nk)
        self.X, self.U = X, U
        xk = X[:, :nk]
        J = ca.sum2(self.stage_map(xk, U, self.K0, self.B0, self.VR)) + term(X[:, nk])
        g = X[:, 1:] - self.step_map(xk, U, self.K0, self.K1, self.B0, self.B1)
        self.cost_fn = ca.Function("J", [X, U], [J])
        self.defect_fn = ca.Function("g", [X, U], [g])
        self.wvec = ca.vertcat(ca.vec(X), ca.vec(U))
        self.g = ca.vec(g)
        self.J = J
        self.slack = slack
        self.n_slack = 0
        if slack:
            # The same problem, smooth: rho h (max_i z_i)+^2 is min over s >= 0,
            # s >= z_i of rho h s^2 (the |.| terms split into their two signs).
            sv = ca.SX.sym("s", N_PEN)
            pieces = penalty_pieces(x, b0, p)
            gi = ca.Function("gi", [x, sv, b0], [ca.vertcat(*[sv[j] - z for j, z in pieces])]).map(nk)
            run = ca.Function("run", [x, u, k0, vr], [running_cost(x, u, k0, vr, h, p)]).map(nk)
            S = ca.MX.sym("S", N_PEN, nk)
            self.J = (
                ca.sum2(run(xk, U, self.K0, self.VR))
                + p["weights"]["penalty"] * h * ca.sumsqr(S)
                + term(X[:, nk])
            )
            self.g_in = ca.vec(gi(xk, S, self.B0))
            self.n_slack = N_PEN * nk
            self.wvec = ca.vertcat(self.wvec, ca.vec(S))
            self.pieces_map = ca.Function(
                "pz", [x, b0], [ca.vertcat(*[ca.fmax(0, ca.mmax(ca.vertcat(*[z for j, z in pieces if j == t]))) for t in range(N_PEN)])]
            ).map(nk)

        # Bounds: x0 fixed, the model's domain elsewhere (inactive at a solution).
        inf = math.inf
        lbx = ca.DM.ones(NX, nk + 1) * -inf
        ubx = ca.DM.ones(NX, nk + 1) * inf
        amax = math.acos(0.1)
        vmin = p["solver"]["min_speed"]
        for j in range(1, nk + 1):
            lbx[V, j] = vmin
            lbx[ALPHA, j], ubx[ALPHA, j] = -amax, amax
            if kap[j] > 0:
                ubx[N_, j] = 0.95 / kap[j]
            elif kap[j] < 0:
                lbx[N_, j] = 0.95 / kap[j]
        for i in range(NX):
            lbx[i, 0] = ubx[i, 0] = self.x0[i]
        self.lbx = ca.vertcat(ca.vec(lbx), -inf * ca.DM.ones(NU * nk))
        self.ubx = ca.vertcat(ca.vec(ubx), inf * ca.DM.ones(NU * nk))
        self.lbx = ca.vertcat(self.lbx, ca.DM.zeros(self.n_slack))
        self.ubx = ca.vertcat(self.ubx, inf * ca.DM.ones(self.n_slack))
        self.expand = expand
        self.solver = None
        self.build_s = time.perf_counter() - t0

    def make_solver(self, opts):
        t0 = time.perf_counter()
        g = ca.vertcat(self.g, self.g_in) if self.slack else self.g
        nlp = {"x": self.wvec, "f": self.J, "g": g}
        o = {
            "expand": self.expand,
            "print_time": False,
            "ipopt": {
                "hessian_approximation": "exact",
                "linear_solver": "mumps",
                "tol": opts.tol,
                "max_iter": opts.max_iter,
                "print_level": opts.print_level,
                "sb": "yes",
                **({"mu_strategy": "adaptive"} if opts.adaptive else {}),
                # A start at a solution: a small barrier does not push the
                # iterate off it before the first step.
                **({"mu_init": opts.mu_init} if opts.mu_init else {}),
                # A bounded run ends with IPOPT's own status
                # (Maximum_WallTime_Exceeded) instead of running on.
                **({"max_wall_time": opts.max_wall_time} if opts.max_wall_time else {}),
                # IPOPT moves a start into its bounds' interior by
                # bound_push (default 1e-2): the slacks of the penalties
                # start at max(0, z), on their bounds, so a start at a
                # solution is moved by up to 1e-2 in every slack, enough
                # to leave for a neighbouring minimum (issue 17, the Edge
                # 500 slowest turn). A tiny push keeps the start.
                **(
                    {
                        "bound_push": opts.bound_push,
                        # IPOPT wants the fractions in (0, 0.5].
                        "bound_frac": min(opts.bound_push, 0.5),
                        "slack_bound_push": opts.bound_push,
                        "slack_bound_frac": min(opts.bound_push, 0.5),
                    }
                    if opts.bound_push
                    else {}
                ),
            },
        }
        self.solver = ca.nlpsol("ipopt", "ipopt", nlp, o)
        self.solver_s = time.perf_counter() - t0

    def mats(self, traj):
        X = ca.DM(traj["xs"]).T
        U = ca.DM(traj["us"]).T
        return X, U

    def cost(self, traj):
        X, U = self.mats(traj)
        return float(self.cost_fn(X, U))

    def defect(self, traj):
        X, U = self.mats(traj)
        return float(ca.mmax(ca.fabs(self.defect_fn(X, U))))

    def cold_start(self):
        vref = self.prob["speed_ref"]
        xs = [[0.0, 0.0, float(v), 0.0, 0.0, 0.0, 0.0] for v in vref]
        xs[0] = list(self.x0)
        return {"xs": xs, "us": [[0.0, 0.0]] * self.nk}

    def solve(self, start):
        X, U = self.mats(start)
        w0 = ca.vertcat(ca.vec(X), ca.vec(U))
        lbg, ubg = 0, 0
        if self.slack:
            # The slacks start at the penalties' own values (feasible).
            s0 = self.pieces_map(X[:, : self.nk], self.B0)
            w0 = ca.vertcat(w0, ca.vec(s0))
            ng, ni = self.g.shape[0], self.g_in.shape[0]
            lbg = ca.DM.zeros(ng + ni)
            ubg = ca.vertcat(ca.DM.zeros(ng), math.inf * ca.DM.ones(ni))
        t0 = time.perf_counter()
        r = self.solver(x0=w0, lbx=self.lbx, ubx=self.ubx, lbg=lbg, ubg=ubg)
        solve_s = time.perf_counter() - t0
        st = self.solver.stats()
        w = r["x"][: NX * (self.nk + 1) + NU * self.nk]
        nxv = NX * (self.nk + 1)
        Xs = ca.reshape(w[:nxv], NX, self.nk + 1)
        Us = ca.reshape(w[nxv:], NU, self.nk)
        traj = {
            "xs": Xs.T.full().tolist(),
            "us": Us.T.full().tolist(),
        }
        return {
            "status": st.get("return_status", "?"),
            "success": bool(st.get("success", False)),
            "iterations": int(st.get("iter_count", -1)),
            "cost": self.cost(traj),
            "nlp_objective": float(r["f"]),
            "max_defect": self.defect(traj),
            "solve_s": solve_s,
            "ipopt_wall_s": float(st.get("t_wall_total", float("nan"))),
            "solution": traj,
        }


def finite(v):
    """NaN and infinities as null (JSON has no such numbers)."""
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, dict):
        return {k: finite(x) for k, x in v.items()}
    if isinstance(v, list):
        return [finite(x) for x in v]
    return v


def check(nlp):
    prob = nlp.prob
    rust = prob.get("rust") or {}
    sol = rust.get("solution")
    if sol is None:
        return {"skipped": "no Rust solution in the dump: " + rust.get("status", "not solved")}
    py = nlp.cost(sol)
    rc = float(rust["cost"])
    rel = abs(py - rc) / max(abs(rc), 1e-300)
    return {
        "rust_cost": rc,
        "python_cost": py,
        "rel_diff": rel,
        "max_defect": nlp.defect(sol),
        "warm_start_cost": nlp.cost(prob["warm_start"]),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dump", help="problem dump (JSON) from the Rust side")
    ap.add_argument("-o", "--out", help="write the results here (JSON); default stdout")
    ap.add_argument("--check", action="store_true", help="only check the cost at the Rust solution")
    ap.add_argument("--starts", default="warm,cold", help="comma list of warm, cold, rust (the Rust solution)")
    ap.add_argument("--problem", type=int, action="append", help="solve only these indices")
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--max-iter", type=int, default=3000)
    ap.add_argument("--print-level", type=int, default=0)
    ap.add_argument("--adaptive", action="store_true", help="IPOPT's adaptive barrier update")
    ap.add_argument("--mu-init", type=float, default=None, help="IPOPT's initial barrier parameter (default its 0.1)")
    ap.add_argument("--max-wall-time", type=float, default=None, help="IPOPT's wall-time limit per start, s")
    ap.add_argument(
        "--bound-push",
        type=float,
        default=None,
        help="IPOPT's bound_push and bound_frac (and the slacks'); default its 1e-2. Small (1e-10) with --starts rust",
    )
    ap.add_argument(
        "--formulation",
        choices=["slack", "penalty"],
        default="slack",
        help="penalties as smooth slack constraints (the same problem; default) or as written",
    )
    ap.add_argument("--no-expand", action="store_true", help="keep the MX graph (slower)")
    opts = ap.parse_args(argv)

    with open(opts.dump) as f:
        data = json.load(f)
    if data.get("format") != FORMAT:
        sys.exit(f"{opts.dump}: format {data.get('format')!r}, expected {FORMAT!r}")
    probs = data["problems"]
    out = {"format": "leanest-ocp-ipopt/1", "casadi": ca.__version__, "problems": []}
    bad = []
    for i, prob in enumerate(probs):
        if opts.problem and i not in opts.problem:
            continue
        t0 = time.perf_counter()
        nlp = Nlp(
            prob,
            expand=not opts.no_expand,
            slack=opts.formulation == "slack",
        )
        res = {"name": prob["name"], "index": i, "nodes": nlp.nk + 1, "check": check(nlp)}
        c = res["check"]
        if "rel_diff" in c and not (c["rel_diff"] <= 1e-9 and c["max_defect"] <= 1e-9):
            bad.append(f"{prob['name']}: rel cost diff {c['rel_diff']:.3e}, defect {c['max_defect']:.3e}")
        if not opts.check:
            nlp.make_solver(opts)
            setup_s = time.perf_counter() - t0
            res["setup_s"] = setup_s
            res["runs"] = {}
            for start in opts.starts.split(","):
                start = start.strip()
                if start == "warm":
                    guess = prob["warm_start"]
                elif start == "cold":
                    guess = nlp.cold_start()
                elif start == "rust":
                    guess = prob["rust"]["solution"]
                else:
                    sys.exit(f"unknown start {start!r}")
                r = nlp.solve(guess)
                r["setup_s"] = setup_s
                r["total_s"] = setup_s + r["solve_s"]
                r["start_cost"] = nlp.cost(guess)
                res["runs"][start] = r
                print(
                    f"{prob['name']} [{start}]: {r['status']} in {r['iterations']} iterations, "
                    f"J = {r['cost']:.10g}, {r['solve_s']:.2f} s (setup {setup_s:.2f} s)",
                    file=sys.stderr,
                )
        out["problems"].append(res)
    text = json.dumps(finite(out), allow_nan=False)
    if opts.out:
        with open(opts.out, "w") as f:
            f.write(text)
    else:
        print(text)
    for b in bad:
        print("cost check failed: " + b, file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
