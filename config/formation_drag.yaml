# Parameters of formation_drag_node, in the ros__parameters layout:
#   formation_drag_node --ros-args --params-file config/formation_drag.yaml
# Every parameter is listed with its default. Lengths are metres, angles
# degrees, times seconds. Names nest with dots on the command line:
#   -p advice.trust_radius:=0.1   -p aircraft.left1.span:=12.0
# Parameters marked (fixed) name DDS entities or seed others at start-up:
# `ros2 param set` refuses to change them while the node runs. Every other
# change is validated as a whole configuration before it is applied.
/**:
  ros__parameters:
    rate_hz: 20.0                 # advice cycles per second (wall or sim time)
    use_sim_time: false           # follow /clock (rosgraph_msgs/msg/Clock)
    stale_timeout_s: 0.5          # an input older than this is stale: its aircraft is left out and flagged

    aircraft_ids: [lead, left1, right1, left2, right2]   # (fixed) topics are <id>/pose, <id>/altitude, ...
    leader: lead                  # the aircraft the offsets are measured from

    pose_source: pose             # (fixed) pose: geometry_msgs/msg/PoseStamped on <id>/pose; odom: nav_msgs/msg/Odometry on <id>/odom
    pose_reference: world         # world: all poses in world_frame; leader: trailers' poses in the leader's body frame
    world_frame: world            # frame id of world poses: ENU (REP 103), or <world_frame>_ned for NED
    leader_frame: lead/base_link  # frame id of relative poses: FLU, or <leader_frame>_ned for FRD
    min_heading_speed: 1.0        # m/s: above it the leader's heading is its velocity's (odometry), below its yaw's
    max_bank_deg: 60.0            # a pose banked (rolled) more is refused: the wing cannot carry the modelled lift; 180: no limit
    max_track_speed: 500.0        # m/s: a pose that jumps from the last faster (plus 1 m of noise) is refused as a second source
    time_align: true              # move every position to the cycle's newest pose stamp along its velocity (odometry's, or from its last two poses)
    altitude_source: range        # (fixed) range: the leader's sensor_msgs/msg/Range on <id>/altitude; pose_z: pose z - ground_elevation; none: no ground
    ground_elevation: 0.0         # world z of the ground (altitude_source: pose_z)

    input_reliability: best_effort  # (fixed) best_effort (sensor-data QoS) or reliable
    input_depth: 5                # (fixed) keep-last depth of the input subscriptions
    publish_markers: true         # (fixed) visualization_msgs/msg/MarkerArray on topics.markers
    managed: false                # (fixed) a lifecycle node: starts unconfigured, publishes only while active (~/change_state, lifecycle_msgs)

    topics:                       # (fixed) relative to the node's namespace unless absolute; remap with -r from:=to
      pose: pose
      odom: odom
      altitude: altitude
      advice: drag_advice         # formation_drag_msgs/msg/FormationAdvice
      drag_ratio: drag_ratio      # <id>/drag_ratio, std_msgs/msg/Float64
      recommended_offset: recommended_offset   # <id>/recommended_offset, geometry_msgs/msg/Vector3Stamped
      formation_setpoint: formation_setpoint   # <id>/formation_setpoint, geometry_msgs/msg/PoseStamped in world_frame (ENU): where a trailer is advised to fly, only once settled
      markers: drag_markers
      diagnostics: /diagnostics   # diagnostic_msgs/msg/DiagnosticArray

    model:                        # the vortex lattice of every wing
      panels: 40                  # spanwise strips per wing, at least 12 (fewer: a trailer's ratio at tip overlap can lose its sign; tests/model/panel_floor.rs)
      spacing: cosine             # cosine (converges fastest), uniform, cosine_midspan
      wake: freestream            # freestream: trailing legs along the flight path; chord: along each chord (the paper's); rollup: rolling up into a sinking pair (docs/model.md, "Wakes")
      rollup_distance: 0.0        # wake: rollup: roll-up distance behind the trailing edge, spans; 0: Spreiter & Sacks's 0.28 A/C_L
      rollup_core: 0.05           # wake: rollup: core radius of the rolled-up vortices, spans
      trim: constant_lift         # constant_lift: trailers pitched to hold their lift (the paper's); lift_and_roll: also held level by their ailerons, which costs induced drag (advice.max_roll must then be 0)
      near_field: lifting_line    # lifting_line: a wing's own bound vortices' chordwise wash left out (no kink artefact on dihedral or winglets); all_vortices: the paper's and AVL's (docs/model.md, "Drag figures")

    wing:                         # (fixed) every aircraft's wing unless aircraft.<id>.* says otherwise
      span: 10.0                  # tip to tip
      root_chord: 1.0
      taper: 1.0                  # tip chord / root chord
      sweep_deg: 0.0              # quarter-chord sweep, positive aft
      dihedral_deg: 0.0
      twist_deg: 0.0              # tip relative to root, positive nose up
      zero_lift_alpha_deg: 0.0    # camber
      planform: trapezoidal       # or elliptic
      alpha_deg: 5.0              # the leader's angle of attack; trailers are trimmed to hold their lift coefficient
      cl_target: 0.0              # a trailer's lift coefficient; 0: the leader's
      aileron_span: 0.25          # each aileron's span, a fraction of the semispan from the tip (model.trim: lift_and_roll)
      cd0: 0.0                    # drag polar C_D = cd0 + k_viscous*C_L^2 + C_Di, for the total-drag (fuel) ratios; 0: none (NaN)
      k_viscous: 0.0

    # aircraft:                   # per-aircraft wings, any subset of the wing keys, e.g.
    #   left1: {span: 12.0, root_chord: 1.2}

    advice:                       # the optimiser of the recommended offsets
      objective: formation        # formation: the total drag; own: each trailer its own
      dy_range: [-2.0, 2.0]       # allowed dy to the leader, leader spans
      dz_range: [-0.5, 0.5]       # allowed dz to the leader, leader spans
      hold_dy: false              # optimise dz only
      trust_radius: 0.25          # largest advised move per cycle, leader spans
      min_separation: 0.1         # smallest distance between two aircraft's root quarter chords, leader spans (their wings are kept clear besides)
      max_roll: 0.0               # largest |rolling-moment coefficient| advised; 0: no limit
      robust_sigma: 0.0           # position error sigma of the robust objective, spans; 0: nominal
      core_radius: 0.25           # vortex core of the model, leader root chords
      trim_rotation: normals      # normals: the trim turns the boundary condition, the lattice stays (fast); geometry: the lattice pitches
      max_iterations: 40          # SQP iterations of one optimisation at most (the optimizer's steps below take fewer)
      tolerance: 1.0e-05          # converged when no offset moves more, leader spans

    optimizer:                    # how the optimiser runs beside the cycles, which publish every drag ratio at rate_hz regardless
      background: true            # (fixed) wall clock: a background task, whose latest result each cycle publishes with its age;
                                  # with use_sim_time (and in the bag replay) it runs inline, so that the output depends on the inputs only
      iterations_per_cycle: 2     # SQP iterations per step (per cycle inline, per result in the background), each going on from the last

    diagnostic_updater:           # /diagnostics, under diagnostic_updater's parameter names
      period: 1.0                 # seconds between two /diagnostics messages, on the node's clock (sim time with use_sim_time, bag time in the replay)
      use_fqn: false              # name the statuses /namespace/node: ... instead of node: ... (the node's name after -r __node:=)
