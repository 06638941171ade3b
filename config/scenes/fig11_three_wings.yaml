# The paper's Fig. 11 baseline (and a point of Fig. 4): three AR 10
# rectangular wings in a V out of ground effect. Delta x = 30 from the
# leader's trailing edge to the trailers' leading edges, so the quarter
# chords are 0.75 + 30 + 0.25 = 31 apart; Delta y = 5, Delta z = 0,
# alpha_1 = 5 deg, constant lift. Paper: formation total CD/CDs = 0.87.
wake: chord
trim: constant_lift
surfaces:
  - {id: lead, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5}
  - {id: left, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5, position: [31, -5, 0]}
  - {id: right, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5, position: [31, 5, 0]}
