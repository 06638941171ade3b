# The paper's Fig. 8: two F/A-18s, trapezoidal wings of span 11.34 m, root
# chord 4.04 m, tip chord 1.68 m (taper 0.416), quarter-chord sweep 20 deg,
# CL = 0.58, streamwise spacing 3 spans (quarter chord to quarter chord).
# Lengths in metres. The reference area is the trapezoid's own 32.43 m^2
# (the default); the paper's 37.16 m^2 is the aircraft's reference area
# (set reference_area: 37.16 to use it; the drag ratios do not change).
# Trailer at the tip-overlap position of the flight test's best point.
wake: freestream
trim: constant_lift
surfaces:
  - {id: lead, span: 11.34, root_chord: 4.04, taper: 0.415842, sweep_deg: 20, panels: 60, alpha_deg: 5, cl_target: 0.58}
  - {id: wing, span: 11.34, root_chord: 4.04, taper: 0.415842, sweep_deg: 20, panels: 60, alpha_deg: 5, position: [34.02, 9.6, -0.6]}
