# The advice bench's case (benches/advice.rs), and the one
# tests/avl/slsqp_baseline.py gives AVL: five AR 10 rectangular wings of 60
# cosine strips in a V, quarter chords 11 chords apart per row and 8 to the
# side, the leader at 5 deg, the ground 2 chords below; the shipped advice
# settings. `formation-drag optimize benches/advice_case.yaml` is its cold
# advice as a whole process, to time against AVL + SLSQP in one run.
wake: freestream
ground_height: 2
surfaces:
  - {id: a, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [0, 0, 0]}
  - {id: b, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [11, -8, 0]}
  - {id: c, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [11, 8, 0]}
  - {id: d, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [22, -16, 0]}
  - {id: e, span: 10, root_chord: 1, panels: 60, alpha_deg: 5, position: [22, 16, 0]}
