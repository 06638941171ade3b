# The paper's Figs 9-10: five AR 10 rectangular wings in a symmetric V,
# Delta x1 = Delta x2 = 10 (trailing edge to leading edge: quarter chords 11
# apart per row), Delta z = 0, alpha_1 = 5 deg, here at Delta y1 = 5 and
# Delta y2 = 10 (the second row relative to the leader).
wake: chord
trim: constant_lift
surfaces:
  - {id: lead, span: 10, root_chord: 1, panels: 60, alpha_deg: 5}
  - {id: left1, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [11, -5, 0]}
  - {id: right1, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [11, 5, 0]}
  - {id: left2, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [22, -10, 0]}
  - {id: right2, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [22, 10, 0]}
