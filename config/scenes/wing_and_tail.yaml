# One aircraft with two surfaces: a tapered, swept wing with wash-out and a
# winglet, and a tailplane 4 m behind it at -2 deg relative incidence. The
# aircraft's results sum both; trim pitches them together about the wing's
# root quarter chord. Lengths in metres.
wake: freestream
trim: constant_lift
surfaces:
  - id: wing
    aircraft: glider
    span: 15
    root_chord: 1.2
    taper: 0.5
    sweep_deg: 2
    dihedral_deg: 3
    twist_deg: -2
    alpha_deg: 4
    zero_lift_alpha_deg: -2
    panels: 60
    cl_target: 0.8
    sections:
      - {length: 0.5, taper: 0.6, sweep_deg: 30, dihedral_deg: 75, twist_deg: -3, panels: 6}
  - {id: tail, aircraft: glider, span: 3, root_chord: 0.5, taper: 0.7, panels: 20, alpha_deg: 2, position: [4, 0, 0.3]}
