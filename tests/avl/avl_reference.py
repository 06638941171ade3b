#!/usr/bin/env python3
"""AVL reference numbers for formation_drag, computed with optvl (AVL 3.52 wrapped).

Run with a venv that has optvl (`python3 -m venv V && V/bin/pip install optvl numpy`):
    V/bin/python tests/avl/avl_reference.py
Prints one JSON object on stdout (AVL's own chatter goes to stdout too, before it,
so the JSON is also written to the file given by --out, default avl_reference.json
next to this script).

Geometry conventions (all cases):
  * flat plate (no airfoil => no camber), Nchord = 1, Cspace = 0, Mach 0
  * each wing is ONE full-span SURFACE with two SECTIONs (tip-to-tip), no YDUPLICATE,
    iYsym = 0, so 'Nspan' in the file = number of panels over the full span.
  * wing LE at x = x_qc - c/4, z = z0; AVL does NOT tilt the geometry with alpha
    (alpha only rotates the freestream); trailing legs along +x (body axis).
  * Sref = planform area of ONE wing (10), Cref = 1, Bref = 10 (one wing's span),
    XYZref = (0.25, 0, 0) = leader root quarter chord.
  * all coefficients nondimensional (q = 1/2 rho V^2 = 1/2, AVL units); angles in deg
    unless the key says _per_rad.
"""
import argparse
import atexit
import shutil
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from optvl import OVLSolver
import optvl

SPAN = 10.0
CHORD = 1.0
SREF = SPAN * CHORD
DEG = math.pi / 180.0

TMPDIR = tempfile.mkdtemp(prefix="avlref_")
atexit.register(shutil.rmtree, TMPDIR, True)


# --------------------------------------------------------------------------- geometry
def wing(name, x_qc=0.25, y_c=0.0, z=0.0, n=120, sspace=0.0, angle=0.0, comp=None,
         span=SPAN, chord=CHORD):
    return dict(name=name, x_qc=x_qc, y_c=y_c, z=z, n=n, sspace=sspace, angle=angle,
                comp=comp, span=span, chord=chord)


def avl_text(surfaces, izsym=0, zsym=0.0, title="formation_drag reference"):
    L = [title,
         "0.0                      ! Mach",
         f"0 {izsym:d} {zsym:.6f}       ! iYsym iZsym Zsym",
         f"{SREF:.6f} {CHORD:.6f} {SPAN:.6f}   ! Sref Cref Bref",
         "0.25 0.0 0.0             ! Xref Yref Zref"]
    for s in surfaces:
        xle = s["x_qc"] - 0.25 * s["chord"]
        L += ["#", "SURFACE", s["name"],
              f"1 0.0 {s['n']:d} {s['sspace']:.4f}   ! Nchord Cspace Nspan Sspace"]
        if s["comp"] is not None:
            L += ["COMPONENT", f"{s['comp']:d}"]
        if s["angle"] != 0.0:
            L += ["ANGLE", f"{s['angle']:.12f}"]
        for yy in (s["y_c"] - 0.5 * s["span"], s["y_c"] + 0.5 * s["span"]):
            L += ["SECTION", f"{xle:.6f} {yy:.6f} {s['z']:.6f} {s['chord']:.6f} 0.0"]
    return "\n".join(L) + "\n"


_count = [0]


def write_avl(surfaces, **kw):
    _count[0] += 1
    path = os.path.join(TMPDIR, f"case{_count[0]:03d}.avl")
    with open(path, "w") as f:
        f.write(avl_text(surfaces, **kw))
    return path


def load(surfaces, **kw):
    return OVLSolver(geo_file=write_avl(surfaces, **kw))


# --------------------------------------------------------------------------- helpers
def run_alpha(s, alpha):
    s.set_constraint("alpha", "alpha", float(alpha))
    s.execute_run()
    return s.get_total_forces()


def run_cl(s, cl):
    """AVL's own trim: alpha -> CL (total CL)."""
    s.set_constraint("alpha", "CL", float(cl))
    s.execute_run()
    f = s.get_total_forces()
    f = dict(f)
    f["alpha"] = float(s.get_variable("alpha"))
    return f


def fl(d, keys=("CL", "CDi", "CDff", "CLff", "e")):
    return {k: float(d[k]) for k in keys}


def strip_trefftz_cd(s):
    """Per-strip Trefftz drag, same formula as ATPFORC: GAMS*(DZT*VY-DYT*VZ)/SREF
    = GAMS*DWWAKE*DST/SREF.  Returns array over strips (Nchord=1 => GAMS=GAM)."""
    ns = s.get_num_strips()
    gam = s.get_avl_fort_arr("VRTX_R", "GAM")[:ns]   # 1 vortex per strip
    dw = s.get_avl_fort_arr("STRP_R", "DWWAKE")[:ns]
    rv1 = s.get_avl_fort_arr("VRTX_R", "RV1")[:ns]
    rv2 = s.get_avl_fort_arr("VRTX_R", "RV2")[:ns]
    dst = np.hypot(rv2[:, 1] - rv1[:, 1], rv2[:, 2] - rv1[:, 2])
    sref = float(s.get_avl_fort_arr("CASE_R", "SREF"))
    return gam * dw * dst / sref


def surface_data(s):
    """Per-surface CL, CDi (near field, Sref-normalised) and CDff (Trefftz strip sum)."""
    sf = s.get_surface_forces()
    names = s.get_surface_names()
    nj = s.get_avl_fort_arr("SURF_I", "NJ")[:len(names)]
    cdff_strip = strip_trefftz_cd(s)
    out, j0 = {}, 0
    for i, nm in enumerate(names):
        out[nm] = dict(CL=float(sf[nm]["CL"]), CDi=float(sf[nm]["CDi"]),
                       CDff=float(cdff_strip[j0:j0 + nj[i]].sum()))
        j0 += nj[i]
    return out, float(cdff_strip.sum())


# --------------------------------------------------------------------------- case a/b
def single_wing(n, sspace):
    s = load([wing("Wing", n=n, sspace=sspace)])
    ns = int(s.get_num_strips())
    r5 = run_alpha(s, 5.0)
    res = dict(n_strips_total=ns, sspace=sspace, alpha5=fl(r5))
    res["alpha5"]["CLa_avl_per_rad"] = float(s.get_stab_derivs()["dCL/dalpha"])
    _, cdff_sum = surface_data(s)
    res["alpha5"]["CDff_stripsum_check"] = cdff_sum
    r001 = run_alpha(s, 0.01)
    cla001 = float(s.get_stab_derivs()["dCL/dalpha"])
    r1 = run_alpha(s, 1.0)
    res["CL_alpha0.01"] = float(r001["CL"])
    res["CL_alpha1"] = float(r1["CL"])
    res["CLalpha_secant_0.01_1_per_rad"] = float((r1["CL"] - r001["CL"]) / (0.99 * DEG))
    res["CLalpha_CL0.01_over_alpha_per_rad"] = float(r001["CL"] / (0.01 * DEG))
    res["CLa_avl_at_alpha0.01_per_rad"] = cla001
    res["CDi_over_CL2_at_alpha5"] = float(r5["CDi"] / r5["CL"] ** 2)
    res["CDff_over_CL2_at_alpha5"] = float(r5["CDff"] / r5["CL"] ** 2)
    return res, s


# --------------------------------------------------------------------------- case c
def ground_effect(n=120, sspace=0.0, h=1.0):
    s_oge = load([wing("Wing", n=n, sspace=sspace)])
    oge = run_alpha(s_oge, 5.0)
    cl_t = float(oge["CL"])
    s_ige = load([wing("Wing", n=n, sspace=sspace)], izsym=1, zsym=-h)
    ige5 = run_alpha(s_ige, 5.0)
    ige = run_cl(s_ige, cl_t)
    return dict(
        h_over_c=h, n=n, sspace=sspace, izsym=1, zsym=-h,
        oge_alpha5=fl(oge),
        ige_alpha5=fl(ige5),
        ige_trimmed=dict(fl(ige), alpha_deg=ige["alpha"]),
        ratio_CDi_nearfield_equalCL=float(ige["CDi"] / oge["CDi"]),
        ratio_CDff_trefftz_equalCL=float(ige["CDff"] / oge["CDff"]),
        ratio_CDi_equal_alpha5=float(ige5["CDi"] / oge["CDi"]),
        ratio_CL_equal_alpha5=float(ige5["CL"] / oge["CL"]),
    )


# --------------------------------------------------------------------------- case d
def pair(n, sspace, dx=31.0, dy=7.85, dz=0.0, same_component=False, alpha=5.0):
    comp = (1, 1) if same_component else (None, None)
    surfs = [wing("Leader", n=n, sspace=sspace, comp=comp[0]),
             wing("Trailer", x_qc=0.25 + dx, y_c=dy, z=dz, n=n, sspace=sspace, comp=comp[1])]
    s = load(surfs)

    def evaluate(theta):
        s.set_surface_param("Trailer", "angle", float(theta))   # ADDINC, deg; updates geometry
        run_alpha(s, alpha)
        sd, _ = surface_data(s)
        return sd

    # secant on trailer incidence: CL_trailer(theta) = CL_leader(theta)
    th0, th1 = 0.0, -0.5
    f0 = (lambda d: d["Trailer"]["CL"] - d["Leader"]["CL"])(evaluate(th0))
    sd = evaluate(th1)
    f1 = sd["Trailer"]["CL"] - sd["Leader"]["CL"]
    it = 0
    while abs(f1) > 1e-12 and it < 30:
        th0, th1, f0 = th1, th1 - f1 * (th1 - th0) / (f1 - f0), f1
        sd = evaluate(th1)
        f1 = sd["Trailer"]["CL"] - sd["Leader"]["CL"]
        it += 1
    tot = s.get_total_forces()
    cl_t = sd["Leader"]["CL"]
    # check set_surface_param against a fresh file load with ANGLE
    surfs[1]["angle"] = th1
    s_chk = load(surfs)
    run_alpha(s_chk, alpha)
    sd_chk, _ = surface_data(s_chk)
    # solo wing at the same CL
    s1 = load([wing("Wing", n=n, sspace=sspace)])
    solo = run_cl(s1, cl_t)
    # closest approach (in y) of a trailer bound-vortex midpoint (force point) / control
    # point to a leader trailing leg, in units of the local leader strip width
    ns = n
    rv1 = s.get_avl_fort_arr("VRTX_R", "RV1")[:2 * ns]
    rv2 = s.get_avl_fort_arr("VRTX_R", "RV2")[:2 * ns]
    rv = s.get_avl_fort_arr("VRTX_R", "RV")[:2 * ns]
    legs = np.unique(np.concatenate([rv1[:ns, 1], rv2[:ns, 1]]))
    wl = np.diff(legs)
    ytr = rv[ns:, 1]
    k = np.clip(np.searchsorted(legs, ytr), 1, len(legs) - 1)
    dist = np.minimum(np.abs(ytr - legs[k - 1]), np.abs(legs[k] - ytr))
    inside = (ytr > legs[0]) & (ytr < legs[-1])
    rel = dist[inside] / wl[k[inside] - 1]
    return dict(
        n_per_wing=n, sspace=sspace, same_component=same_component,
        min_dist_trailer_pt_to_leader_leg_over_leader_strip_width=float(rel.min()),
        trailer_angle_deg=float(th1), secant_iters=it + 2,
        CL_leader=cl_t, CL_trailer=sd["Trailer"]["CL"],
        CDi_leader=sd["Leader"]["CDi"], CDi_trailer=sd["Trailer"]["CDi"],
        CDff_leader=sd["Leader"]["CDff"], CDff_trailer=sd["Trailer"]["CDff"],
        CDi_total=float(tot["CDi"]), CDff_total=float(tot["CDff"]),
        solo_alpha_deg=solo["alpha"], solo_CDi=float(solo["CDi"]), solo_CDff=float(solo["CDff"]),
        ratio_trailer_CDi_nearfield=sd["Trailer"]["CDi"] / float(solo["CDi"]),
        ratio_trailer_CDff_trefftz=sd["Trailer"]["CDff"] / float(solo["CDff"]),
        ratio_leader_CDi_nearfield=sd["Leader"]["CDi"] / float(solo["CDi"]),
        formation_excess_nearfield=(float(tot["CDi"]) - float(solo["CDi"])) / float(solo["CDi"]),
        formation_excess_trefftz=(float(tot["CDff"]) - float(solo["CDff"])) / float(solo["CDff"]),
        check_fresh_load_abs_diff_CDi_trailer=abs(sd_chk["Trailer"]["CDi"] - sd["Trailer"]["CDi"]),
        check_fresh_load_abs_diff_CL_trailer=abs(sd_chk["Trailer"]["CL"] - sd["Trailer"]["CL"]),
    )


# --------------------------------------------------------------------------- case e
V5 = [(0.0, 0.0), (10.0, 8.0), (10.0, -8.0), (20.0, 16.0), (20.0, -16.0)]


def v_surfs(n):
    return [wing(f"W{i}", x_qc=0.25 + dx, y_c=dy, n=n) for i, (dx, dy) in enumerate(V5)]


def timing(surfs, reps_first=7, reps_alpha=25):
    path = write_avl(surfs)
    t_load, t_first = [], []
    for _ in range(reps_first):
        t0 = time.perf_counter()
        s = OVLSolver(geo_file=path)
        t1 = time.perf_counter()
        run_alpha(s, 5.0)
        t2 = time.perf_counter()
        t_load.append(t1 - t0)
        t_first.append(t2 - t0)
        del s
    s = OVLSolver(geo_file=path)
    run_alpha(s, 5.0)
    t_new = []
    for k in range(reps_alpha):
        a = 4.0 + 0.05 * k
        t0 = time.perf_counter()
        run_alpha(s, a)
        t_new.append(time.perf_counter() - t0)
    return dict(n_strips=int(s.get_num_strips()),
                median_load_s=statistics.median(t_load),
                median_first_solve_incl_load_s=statistics.median(t_first),
                median_solve_only_first_s=statistics.median([b - a for a, b in zip(t_load, t_first)]),
                median_new_alpha_s=statistics.median(t_new),
                reps_first=reps_first, reps_alpha=reps_alpha,
                CL_total_last=float(s.get_total_forces()["CL"]))


OVERFLOW_SNIPPET = r"""
import sys
from optvl import OVLSolver
s = OVLSolver(geo_file=sys.argv[1])
print('PY: loaded, get_num_strips =', s.get_num_strips(), flush=True)
s.set_constraint('alpha', 'alpha', 5.0)
s.execute_run()
print('PY: solved, CL =', s.get_total_forces()['CL'], flush=True)
"""


def overflow_check(surfs, ydup=False, tag=""):
    if ydup:   # same V but each wing as a YDUPLICATE'd half (n/2 per half)
        txt = avl_text([])
        for i, (dx, dy) in enumerate(V5):
            txt += ("#\nSURFACE\nW%d\n1 0.0 %d 0.0\nYDUPLICATE\n%.6f\n"
                    "SECTION\n%.6f %.6f 0 1 0\nSECTION\n%.6f %.6f 0 1 0\n"
                    % (i, surfs[0]["n"] // 2, dy, dx, dy, dx, dy + 5.0))
        path = os.path.join(TMPDIR, f"overflow_ydup{tag}.avl")
        open(path, "w").write(txt)
    else:
        path = write_avl(surfs)
    p = subprocess.run([sys.executable, "-c", OVERFLOW_SNIPPET, path],
                       capture_output=True, text=True, timeout=120)
    lines = [l.rstrip() for l in (p.stdout + p.stderr).splitlines() if l.strip()]
    keep = [l for l in lines if ("PY:" in l or "overflow" in l.lower() or "NSMAX" in l
                                  or "STOP" in l or "rror" in l or "ault" in l)]
    return dict(returncode=p.returncode, relevant_output=keep[-8:])


# --------------------------------------------------------------------------- case f
def flat_ground(n, sspace, h):
    """Incidence by ANGLE (normals only) at alpha = 0: the lattice, its legs and
    the free stream are all parallel to the ground, the model formation_drag
    builds for a wing with zero-lift angle -5 deg at alpha 0."""
    out = {}
    for key, izsym in (("oge", 0), ("ige", 1)):
        s = load([wing("Wing", n=n, sspace=sspace, angle=5.0)], izsym=izsym, zsym=-h)
        out[key] = fl(run_alpha(s, 0.0))
        del s
    out["ratio_CDi_over_CL2"] = (out["ige"]["CDi"] / out["ige"]["CL"] ** 2) / (
        out["oge"]["CDi"] / out["oge"]["CL"] ** 2)
    return out


def write_json(results, path):
    """Writes the results to `path` and prints them (AVL's own chatter goes
    to stdout too, so the file is the one to read)."""
    js = json.dumps(results, indent=1, default=float)
    with open(path, "w") as f:
        f.write(js + "\n")
    print(js)


# --------------------------------------------------------------------------- main
def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "avl_reference.json"))
    ap.add_argument("--no-timing", action="store_true")
    args = ap.parse_args()

    R = {}
    s0 = load([wing("Wing")])
    R["versions"] = dict(optvl=optvl.__version__,
                         avl_VERSION=round(float(s0.get_avl_fort_arr("CASE_R", "VERSION")), 4),
                         NSMAX=int(s0.NSMAX), NVMAX=int(s0.NVMAX), numpy=np.__version__,
                         python=sys.version.split()[0])
    R["setup"] = ("one full-span SURFACE (2 SECTIONs tip-to-tip), no YDUPLICATE, iYsym=0; "
                  "Nspan = panels over full span; Nchord=1; Sref=10 Cref=1 Bref=10; "
                  "Xref=(0.25,0,0); flat plate; Mach 0; default CORE (VRCOREC=0, VRCOREW=2)")
    del s0

    R["a_rect_uniform_120"], _ = single_wing(120, 0.0)
    R["b_rect_cosine_120"], _ = single_wing(120, 1.0)
    R["c_ground_h1_uniform_120"] = ground_effect(120, 0.0, 1.0)
    R["c_ground_h1_cosine_120"] = ground_effect(120, 1.0, 1.0)
    R["f_flat_ground_h1_uniform_120"] = flat_ground(120, 0.0, 1.0)

    R["d_pair_dx31_dy7.85"] = []
    for same, ns in ((False, (30, 60, 120, 240)), (True, (60, 120))):
        for sspace in (0.0, 1.0):
            for n in ns:
                R["d_pair_dx31_dy7.85"].append(pair(n, sspace, same_component=same))

    if not args.no_timing:
        R["e_timing_1x120"] = timing([wing("Wing", n=120)])
        R["e_timing_5x100_V"] = timing(v_surfs(100))
        R["e_5x120_overflow"] = overflow_check(v_surfs(120))
        R["e_5x120_overflow_ydup"] = overflow_check(v_surfs(120), ydup=True)

    write_json(R, args.out)


if __name__ == "__main__":
    main()
