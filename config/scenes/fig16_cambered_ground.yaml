# The paper's Fig. 16: one cambered wing at a negative incidence in ground
# effect (a race-car wing). AR 10 rectangular; its zero-lift angle of
# 5.84 deg gives this lattice the paper's out-of-ground CL of -0.578 at
# alpha = -1 deg (and -0.914 at -5 deg). Quarter chord half a chord above
# the ground. `formation-drag sweep ... --param h` traces the figure.
wake: chord
trim: none
ground_height: 0.5
surfaces:
  - {id: wing, span: 10, root_chord: 1, panels: 120, alpha_deg: -1, zero_lift_alpha_deg: 5.84}
