# The paper's Fig. 7: an AR 2 delta wing: span 2, root chord 2, pointed
# tips and a straight trailing edge, so the leading edge is swept
# atan(2) = 63.43 deg and the quarter-chord line atan(1.5) = 56.31 deg.
# Alpha 10 deg. Compare CL with the potential term of Polhamus' theory,
# K_p sin(a) cos^2(a).
wake: chord
trim: none
surfaces:
  - {id: delta, span: 2, root_chord: 2, taper: 0, sweep_deg: 56.309932474, panels: 60, alpha_deg: 10}
