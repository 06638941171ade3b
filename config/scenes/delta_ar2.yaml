# The paper's Fig. 7: an AR 2 delta wing (span 2, root chord 2, pointed tips,
# leading-edge sweep 45 deg, so quarter-chord sweep atan(1/2) = 26.565 deg)
# at alpha = 10 deg. Compare CL with the potential term of Polhamus' theory.
wake: chord
trim: none
surfaces:
  - {id: delta, span: 2, root_chord: 2, taper: 0, sweep_deg: 26.56505118, panels: 60, alpha_deg: 10}
