#!/usr/bin/env python3
"""AVL 3.52 (optvl) reference numbers for the Trefftz-plane check and the kink artefact.

Run with a venv that has optvl (`python3 -m venv V && V/bin/pip install optvl numpy`), from
outside the repository's tests/avl directory's parent being sys.path[0] (as avl_reference.py):
    V/bin/python tests/avl/avl_trefftz.py
Writes tests/avl/avl_trefftz.json (read by tests/model/trefftz.rs) and prints it.

Cases (conventions of avl_reference.py: flat plates, Nchord = 1, Mach 0, Sref = one wing's
planform area, default CORE, one SURFACE per wing, tip to tip, no YDUPLICATE):
  * flat_cosine_N:      the AR 10 rectangular plate, cosine spacing (Sspace 1), alpha 5 deg;
  * v_D_N:              one AR 10 wing whose halves have dihedral D deg (a V), uniform strips,
                        N/2 per half (SECTION-wise Nspan), alpha 5 deg: the kink artefact;
  * v_D_N_normals:      the same V at alpha 0 with ANGLE 5 (the normals turned, geometry flat);
  * flat_normals_N:     the flat plate at alpha 0 with ANGLE 5, cosine;
  * swept_30_N(_normals): one wing of 30 deg quarter-chord sweep, uniform, N/2 per half;
  * winglet_N:          the flat plate with a 1-chord section at 70 deg dihedral on each tip
                        (N/5 strips each), uniform;
  * stagger_dihedral:   three wings of 10 deg dihedral, 40 uniform strips each, the trailers at
                        dx = 10, dy = +-8 chords, all at alpha 5 deg (geometric: legs along the
                        chord), one COMPONENT (no core between them), no trim.
Each case gives total CL, CDi (near field), CDff (Trefftz), and per surface CL, CDi, CDff
(the strip sum of TPFORC, as avl_reference.py's strip_trefftz_cd).
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import avl_reference as ar  # noqa: E402
import optvl  # noqa: E402

SPAN, CHORD = ar.SPAN, ar.CHORD


def polyline_text(surfaces, title="formation_drag trefftz reference"):
    """AVL text for wings given by their quarter-chord polylines: each surface dict has name,
    pts (quarter-chord points (x, y, z), tip to tip), ns (uniform or cosine strips per interval),
    sspace and angle (deg, ANGLE: the normals turned)."""
    L = [title, "0.0                      ! Mach", "0 0 0.0                  ! iYsym iZsym Zsym",
         f"{ar.SREF:.6f} {CHORD:.6f} {SPAN:.6f}   ! Sref Cref Bref", "0.25 0.0 0.0             ! Xref Yref Zref"]
    for s in surfaces:
        L += ["#", "SURFACE", s["name"], "1 0.0   ! Nchord Cspace", "COMPONENT", "1"]
        if s["angle"] != 0.0:
            L += ["ANGLE", f"{s['angle']:.12f}"]
        for k, (x, y, z) in enumerate(s["pts"]):
            tail = f" {s['ns'][k]:d} {s['sspace']:.4f}" if k < len(s["ns"]) else ""
            L += ["SECTION", f"{x - 0.25 * CHORD:.12f} {y:.12f} {z:.12f} {CHORD:.6f} 0.0{tail}"]
    return "\n".join(L) + "\n"


def load(surfaces):
    ar._count[0] += 1
    path = os.path.join(ar.TMPDIR, f"trefftz{ar._count[0]:03d}.avl")
    with open(path, "w") as f:
        f.write(polyline_text(surfaces))
    return optvl.OVLSolver(geo_file=path)


def wing(name, n, dihedral=0.0, sweep=0.0, sspace=0.0, angle=0.0, x_qc=0.25, y_c=0.0, z=0.0,
         winglet=None):
    """A wing of span SPAN (along the surface) whose halves have a dihedral and a sweep of the
    quarter chord (deg); a root section when either is set; `winglet` = (length, dihedral deg,
    strips) adds an outboard section on each side."""
    h, d, sw = 0.5 * SPAN, math.radians(dihedral), math.radians(sweep)
    tip = (h * math.tan(sw), h * math.cos(d), h * math.sin(d))
    right = [tip]
    if dihedral or sweep or winglet:
        right = [(0.0, 0.0, 0.0), tip]
        ns = [n // 2]
    else:
        ns = [n]
    if winglet:
        length, wd, wn = winglet
        wd = math.radians(wd)
        right.append((tip[0], tip[1] + length * math.cos(wd), tip[2] + length * math.sin(wd)))
        ns = [wn] + ns + ns + [wn]
    elif len(right) == 2:
        ns = ns + ns
    left = [(x, -y, zz) for (x, y, zz) in reversed(right) if y != 0.0]
    pts = [(x_qc + x, y_c + y, z + zz) for (x, y, zz) in left + (right if len(right) > 1 and right[0] == (0.0, 0.0, 0.0) else right)]
    return dict(name=name, pts=pts, ns=ns, sspace=sspace, angle=angle)


def case(surfaces, alpha):
    s = load(surfaces)
    tot = ar.run_alpha(s, alpha)
    per, cdff_sum = ar.surface_data(s)
    return dict(alpha=alpha, CL=float(tot["CL"]), CDi=float(tot["CDi"]), CDff=float(tot["CDff"]),
                CLff=float(tot["CLff"]),
                CDff_stripsum=cdff_sum, surfaces=per)


def main():
    R = {"versions": dict(optvl=optvl.__version__), "cases": {}}
    C = R["cases"]
    for n in (40, 120, 240):
        C[f"flat_cosine_{n}"] = case([wing("W", n, sspace=1.0)], 5.0)
        C[f"flat_normals_{n}"] = case([wing("W", n, sspace=1.0, angle=5.0)], 0.0)
    for dih in (30.0, 60.0):
        for n in (40, 120, 240):
            C[f"v_{dih:.0f}_{n}"] = case([wing("W", n, dihedral=dih)], 5.0)
            C[f"v_{dih:.0f}_{n}_normals"] = case([wing("W", n, dihedral=dih, angle=5.0)], 0.0)
    for n in (40, 120):
        C[f"swept_30_{n}"] = case([wing("W", n, sweep=30.0)], 5.0)
        C[f"swept_30_{n}_normals"] = case([wing("W", n, sweep=30.0, angle=5.0)], 0.0)
        C[f"winglet_{n}"] = case([wing("W", n, winglet=(1.0, 70.0, n // 5))], 5.0)
    C["stagger_dihedral"] = case([wing("Lead", 40, dihedral=10.0),
                                  wing("Left", 40, dihedral=10.0, x_qc=10.25, y_c=-8.0),
                                  wing("Right", 40, dihedral=10.0, x_qc=10.25, y_c=8.0)], 5.0)
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "avl_trefftz.json")
    js = json.dumps(R, indent=1)
    with open(out, "w") as f:
        f.write(js + "\n")
    print(js)


if __name__ == "__main__":
    main()
