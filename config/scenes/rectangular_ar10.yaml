# AVL's validation case: a flat rectangular AR 10 plate, 120 uniform strips,
# alpha 5 deg, legs along the chord, no ground. AVL 3.52 on the same lattice:
# CL = 0.42140, CDi = 0.005818 (near field). Lengths in root chords.
wake: chord
trim: none
surfaces:
  - {id: wing, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5}
