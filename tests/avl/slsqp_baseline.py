#!/usr/bin/env python3
"""Baseline: what formation advice costs today with AVL + scipy SLSQP + finite differences.

Run (optvl must NOT have /tmp as sys.path[0] / CWD):
    python3 -m venv V && V/bin/pip install optvl scipy numpy
    mkdir -p SCRATCH && cd SCRATCH && V/bin/python REPO/tests/avl/slsqp_baseline.py --modes inplace --no-extra

Case (lengths in chords): five AR 10 rectangular flat wings (span 10, chord 1), one
full-span SURFACE each (geometry helpers from avl_reference.py), Nspan = 60 panels,
Sspace = 1.0 (cosine), Nchord = 1, Mach 0, Sref = 10 for every surface.
  leader quarter chord at (0, 0, 0), alpha = 5 deg (freestream only, as in AVL);
  trailers at quarter-chord offsets (dx, dy, dz) = (11, +-8, 0), (22, +-16, 0) at start;
  ground plane: iZsym = 1, Zsym = -2 (leader 2 chords above ground).
Per objective evaluation: each trailer's surface ANGLE (ADDINC) is trimmed so that
CL_trailer = CL_leader (joint secant = Broyden over the 4 ANGLEs, warm-started from the
previous evaluation's angles and Jacobian; stop when max |dCL| < TRIM_TOL).
Objective: sum over the 5 surfaces of near-field CDi (AVL surface forces), trimmed state.
Variables: (dy, dz) of the 4 trailers (dx fixed); bounds dy0 +- 2.5, dz in [-2.5, 2.5].
Optimiser: scipy.optimize.minimize(method='SLSQP', jac=None -> 2-point FD with scipy's
default absolute step 1.49e-8, options maxiter=50, ftol=1e-9).

Geometry update per evaluation, two ways (both timed, same optimiser settings):
  'reload'  : rewrite the .avl file (full-precision coordinates) and build a new OVLSolver
              -- what a user of plain AVL has to do.
  'inplace' : one OVLSolver; move each trailer with set_surface_param(name, 'translate',
              [0, dy-dy0, dz-dz0]) (AVL's TRANSLATE, XYZTRAN) + update_surfaces().
Extra runs (default on): trim tolerance 1e-13 (so that FD points are really re-trimmed:
with 1e-8 and warm-started angles a 1.5e-8 step leaves |dCL| below tolerance and the FD
gradient is the fixed-ANGLE partial derivative), and 'reload' with every trim restarted from
ANGLE = 0 (no warm start).  fd_gradient_check_at_start quantifies the FD gradient error.
NB: avl_reference.avl_text writes coordinates with %.6f; with FD steps of 1.5e-8 that
would round every perturbation away, so this script writes them with %.17g.

Prints a JSON summary at the end and writes it to slsqp_baseline.json next to this file.
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

T_PROCESS0 = time.perf_counter()
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(1, HERE)            # keep sys.path[0] (script dir) as is; never /tmp

import numpy as np                  # noqa: E402
import scipy                        # noqa: E402
from scipy.optimize import minimize  # noqa: E402
import optvl                        # noqa: E402
from optvl import OVLSolver         # noqa: E402
import avl_reference as ar          # noqa: E402  (geometry helpers: wing(), TMPDIR, SREF...)

T_IMPORTED = time.perf_counter()

N = 60
SSPACE = 1.0
ALPHA = 5.0
IZSYM, ZSYM = 1, -2.0
START = [(11.0, 8.0, 0.0), (11.0, -8.0, 0.0), (22.0, 16.0, 0.0), (22.0, -16.0, 0.0)]
TRAILERS = [f"T{i + 1}" for i in range(len(START))]
NAMES = ["L"] + TRAILERS
X0 = np.array([c for (_, dy, dz) in START for c in (dy, dz)])
BOUNDS = [b for (_, dy, _) in START for b in ((dy - 2.5, dy + 2.5), (-2.5, 2.5))]
CLA_GUESS = 4.5 * math.pi / 180.0   # dCL/dANGLE per deg, initial Broyden Jacobian (diag)


def surfaces(x, angles):
    S = [ar.wing("L", x_qc=0.0, y_c=0.0, z=0.0, n=N, sspace=SSPACE)]
    for i, (dx, _, _) in enumerate(START):
        S.append(ar.wing(TRAILERS[i], x_qc=dx, y_c=float(x[2 * i]), z=float(x[2 * i + 1]),
                         n=N, sspace=SSPACE, angle=float(angles[i])))
    return S


def avl_text_hp(surfs, izsym=IZSYM, zsym=ZSYM):
    """Same file as avl_reference.avl_text, but full-precision numbers (%.17g)."""
    g = lambda v: f"{float(v):.17g}"  # noqa: E731
    L = ["formation_drag SLSQP baseline", "0.0", f"0 {izsym:d} {g(zsym)}",
         f"{g(ar.SREF)} {g(ar.CHORD)} {g(ar.SPAN)}", "0.0 0.0 0.0"]
    for s in surfs:
        xle = s["x_qc"] - 0.25 * s["chord"]
        L += ["#", "SURFACE", s["name"], f"1 0.0 {s['n']:d} {g(s['sspace'])}"]
        if s["angle"] != 0.0:
            L += ["ANGLE", g(s["angle"])]
        for yy in (s["y_c"] - 0.5 * s["span"], s["y_c"] + 0.5 * s["span"]):
            L += ["SECTION", f"{g(xle)} {g(yy)} {g(s['z'])} {g(s['chord'])} 0.0"]
    return "\n".join(L) + "\n"


class Formation:
    def __init__(self, mode, trim_tol, warm_trim=True):
        self.mode, self.trim_tol, self.warm_trim = mode, trim_tol, warm_trim
        self.theta = np.zeros(len(TRAILERS))
        self.J = np.eye(len(TRAILERS)) * CLA_GUESS
        self.solver = None
        self.path = os.path.join(ar.TMPDIR, "slsqp_case.avl")
        self.log = []          # one entry per objective evaluation
        self.n_solves = 0
        if mode == "inplace":
            self._load(X0)

    def _load(self, x):
        with open(self.path, "w") as f:
            f.write(avl_text_hp(surfaces(x, self.theta)))
        self.solver = None     # drop the previous instance first
        self.solver = OVLSolver(geo_file=self.path)
        self.solver.set_constraint("alpha", "alpha", ALPHA)

    def _move(self, x):
        if self.mode == "reload":
            self._load(x)      # angles are written into the file (ANGLE)
        else:
            for i, (_, dy0, dz0) in enumerate(START):
                self.solver.set_surface_param(
                    TRAILERS[i], "translate",
                    np.array([0.0, x[2 * i] - dy0, x[2 * i + 1] - dz0]), update_geom=False)

    def _resid(self, theta, geometry_changed):
        s = self.solver
        for i, nm in enumerate(TRAILERS):
            s.set_surface_param(nm, "angle", float(theta[i]), update_geom=False)
        s.avl.update_surfaces()
        s.execute_run()
        self.n_solves += 1
        sf = s.get_surface_forces()
        cl = np.array([sf[nm]["CL"] for nm in TRAILERS])
        return cl - sf["L"]["CL"], sf

    def trim(self):
        if not self.warm_trim:     # naive user: every evaluation trims from ANGLE = 0
            self.theta = np.zeros(len(TRAILERS))
            self.J = np.eye(len(TRAILERS)) * CLA_GUESS
        th = self.theta.copy()
        r, sf = self._resid(th, True)
        k = 1
        while np.max(np.abs(r)) >= self.trim_tol:
            if k > 40:
                raise RuntimeError(f"trim did not converge, resid {r}")
            d = -np.linalg.solve(self.J, r)
            th_new = th + d
            r_new, sf = self._resid(th_new, False)
            k += 1
            self.J += np.outer(r_new - r - self.J @ d, d) / (d @ d)   # good Broyden
            th, r = th_new, r_new
        self.theta = th
        return sf, r, k

    def objective(self, x):
        t0 = time.perf_counter()
        self._move(x)
        sf, r, k = self.trim()
        f = float(sum(sf[nm]["CDi"] for nm in NAMES))
        dt = time.perf_counter() - t0
        self.log.append(dict(t=dt, solves=k, f=f, resid=float(np.max(np.abs(r))),
                             zmin=float(np.min(x[1::2]))))
        return f


def optimise(form, x0, maxiter, ftol, eps=None):
    opts = dict(maxiter=maxiter, ftol=ftol)
    if eps is not None:
        opts["eps"] = eps
    n0 = len(form.log)
    t0 = time.perf_counter()
    res = minimize(form.objective, x0, method="SLSQP", jac=None, bounds=BOUNDS, options=opts)
    wall = time.perf_counter() - t0
    L = form.log[n0:]
    sf = form.solver.get_surface_forces()
    return dict(
        wall_s=wall, nfev_counted=len(L), nfev_scipy=int(res.nfev), nit=int(res.nit),
        success=bool(res.success), status=int(res.status), message=str(res.message),
        median_eval_s=statistics.median(e["t"] for e in L),
        mean_eval_s=statistics.mean(e["t"] for e in L),
        median_solves_per_eval=statistics.median(e["solves"] for e in L),
        total_avl_solves=int(sum(e["solves"] for e in L)),
        max_trim_resid=max(e["resid"] for e in L),
        min_trailer_z_visited=min(e["zmin"] for e in L),
        x_final=[float(v) for v in res.x],
        offsets_final={TRAILERS[i]: dict(dx=START[i][0], dy=float(res.x[2 * i]),
                                         dz=float(res.x[2 * i + 1])) for i in range(4)},
        f_final=float(res.fun), f_start=L[0]["f"],
        trailer_angles_deg=[float(t) for t in form.theta],
        CL_surfaces={nm: float(sf[nm]["CL"]) for nm in NAMES},
        CDi_surfaces={nm: float(sf[nm]["CDi"]) for nm in NAMES},
        active_bounds=[i for i, (lo, hi) in enumerate(BOUNDS)
                       if min(res.x[i] - lo, hi - res.x[i]) < 1e-6],
    ), res


def run_case(mode, trim_tol, maxiter, ftol, eps=None, cold_t0=None, warm_trim=True):
    t_form0 = time.perf_counter()
    form = Formation(mode, trim_tol, warm_trim)     # 'inplace' loads here; 'reload' loads per eval
    cold, res = optimise(form, X0.copy(), maxiter, ftol, eps)
    cold["wall_incl_setup_s"] = time.perf_counter() - t_form0
    if cold_t0 is not None:
        cold["wall_since_process_start_s"] = time.perf_counter() - cold_t0
    warm, _ = optimise(form, res.x.copy(), maxiter, ftol, eps)
    return dict(mode=mode, trim_tol=trim_tol, warm_started_trim=warm_trim,
                fd_eps=eps if eps is not None else "scipy default",
                cold=cold, warm_restart_from_converged=warm)


def fd_gradient_check(trim_tol):
    """Gradient at the start point: scipy-style forward FD (h=1.49e-8) at this trim_tol
    vs central FD (h=1e-4) with a tight trim (1e-13).  Measures the FD noise."""
    out = {}
    for tag, tol, h, central in (("forward_h1.49e-8", trim_tol, 1.4901161193847656e-08, False),
                                 ("forward_h1.49e-8_tighttrim", 1e-13, 1.4901161193847656e-08,
                                  False),
                                 ("central_h1e-4_tighttrim", 1e-13, 1e-4, True)):
        form = Formation("inplace", tol)
        f0 = form.objective(X0)
        th0, J0 = form.theta.copy(), form.J.copy()
        g = np.zeros(len(X0))
        for j in range(len(X0)):
            e = np.zeros(len(X0)); e[j] = h
            form.theta, form.J = th0.copy(), J0.copy()
            fp = form.objective(X0 + e)
            if central:
                form.theta, form.J = th0.copy(), J0.copy()
                fm = form.objective(X0 - e)
                g[j] = (fp - fm) / (2 * h)
            else:
                g[j] = (fp - f0) / h
        out[tag] = [float(v) for v in g]
        del form
    ref = np.array(out["central_h1e-4_tighttrim"])
    for tag in ("forward_h1.49e-8", "forward_h1.49e-8_tighttrim"):
        fw = np.array(out[tag])
        out["rel_err_" + tag + "_vs_central"] = float(np.linalg.norm(fw - ref) / np.linalg.norm(ref))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "slsqp_baseline.json"))
    ap.add_argument("--maxiter", type=int, default=50)
    ap.add_argument("--ftol", type=float, default=1e-9)
    ap.add_argument("--trim-tol", type=float, default=1e-8)
    ap.add_argument("--modes", default="reload,inplace")
    ap.add_argument("--no-extra", dest="extra", action="store_false",
                    help="skip the extra runs: tight trim (1e-13) per mode, and 'reload' with "
                         "every trim restarted from ANGLE=0 (naive user)")
    args = ap.parse_args()

    R = dict(versions=dict(optvl=optvl.__version__, scipy=scipy.__version__,
                           numpy=np.__version__, python=sys.version.split()[0]),
             setup=dict(n_per_wing=N, sspace=SSPACE, nchord=1, alpha_deg=ALPHA, iZsym=IZSYM,
                        Zsym=ZSYM, start_offsets=START, bounds=BOUNDS, sref=ar.SREF,
                        maxiter=args.maxiter, ftol=args.ftol, trim_tol=args.trim_tol,
                        objective="sum of 5 surfaces' near-field CDi at trimmed state"),
             import_s=T_IMPORTED - T_PROCESS0)
    runs = []
    first = True
    for mode in args.modes.split(","):
        runs.append(run_case(mode, args.trim_tol, args.maxiter, args.ftol,
                             cold_t0=T_PROCESS0 if first else None))
        first = False
    if args.extra:
        for mode in args.modes.split(","):
            runs.append(run_case(mode, 1e-13, args.maxiter, args.ftol))
        runs.append(run_case("reload", args.trim_tol, args.maxiter, args.ftol, warm_trim=False))
    R["runs"] = runs
    R["fd_gradient_check_at_start"] = fd_gradient_check(args.trim_tol)
    s = OVLSolver(geo_file=os.path.join(ar.TMPDIR, "slsqp_case.avl")) if os.path.exists(
        os.path.join(ar.TMPDIR, "slsqp_case.avl")) else None
    if s is not None:
        R["versions"]["avl_VERSION"] = round(float(s.get_avl_fort_arr("CASE_R", "VERSION")), 4)
    ar.write_json(R, args.out)


if __name__ == "__main__":
    main()
