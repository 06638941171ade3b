# Fig. 11 of the paper at h1 = 5: the three-wing V of fig11_three_wings.yaml
# with the leader's root quarter chord 5 root chords above the ground.
# The leader's chord wake descends at 5 deg and crosses the ground plane
# 57 chords downstream, behind the trailers.
ground_height: 5
wake: chord
trim: constant_lift
surfaces:
  - {id: lead, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5}
  - {id: left, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5, position: [31, -5, 0]}
  - {id: right, span: 10, root_chord: 1, panels: 120, spacing: uniform, alpha_deg: 5, position: [31, 5, 0]}
