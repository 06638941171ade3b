# Table 1 of the paper: alpha_1 = 5 deg, Delta x = 30 (quarter chords 31
# apart), Delta y = 5, at the paper's optimum Delta z = -2.41, where it gives
# a minimum CD/CDs of 0.27 for each trailer. Three AR 10 rectangular wings,
# 120 uniform strips (the paper's N), chord wake, constant lift.
wake: chord
trim: constant_lift
surfaces:
  - {id: lead, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5}
  - {id: left, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5, position: [31, -5, -2.41]}
  - {id: right, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5, position: [31, 5, -2.41]}
