# Two F-16-like wings (the F-16's published wing data: span 9.45 m, area
# 27.87 m^2, taper 0.2275, leading-edge sweep 40 deg, hence a root chord of
# 4.805 m and a quarter-chord sweep of 32.73 deg), both trimmed to CL = 0.4,
# 3 spans apart, in the rolled-up wake (docs/model.md, "Wakes"). The trailer sits
# at the optimum `formation-drag optimize` finds with the advice's default
# settings: 13.6 % tip overlap, 5.5 % of the span below the leader, inside
# AFIT's flight-test region (7.9-19.9 % overlap, 3.2-7.3 % below).
# Lengths in metres.
wake: rollup
rollup: {core: 0.05}
core_radius: 0.4725
trim: constant_lift
surfaces:
  - {id: lead, span: 9.45, root_chord: 4.805, taper: 0.2275, sweep_deg: 32.73, panels: 40, alpha_deg: 4, cl_target: 0.4}
  - {id: wing, span: 9.45, root_chord: 4.805, taper: 0.2275, sweep_deg: 32.73, panels: 40, alpha_deg: 4, position: [28.35, 8.165, -0.516]}
