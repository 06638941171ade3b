# One cycle of formation_drag_node: the drag of every aircraft where it is
# now and where each trailing aircraft should fly to cut it.
#
# header.stamp is the stamp of the newest input used in this cycle;
# header.frame_id names the leader's flight-path frame the offsets are in.
# The drag ratios are of this cycle's poses. The recommendation is the
# optimiser's latest result, which may be of earlier poses (it runs beside
# the cycle, a few iterations at a time): recommendation_stamp says which,
# and each wing's status whether it has settled.

std_msgs/Header header

uint8 OBJECTIVE_FORMATION = 0     # minimise the formation's total drag
uint8 OBJECTIVE_OWN = 1           # each trailer minimises its own drag

string leader_id
uint8 objective
WingAdvice[] wings                # every configured aircraft, leader first

float64 formation_drag_ratio              # sum of induced drags over the sum alone, now
float64 predicted_formation_drag_ratio    # the same at the recommended offsets
float64 formation_total_drag_ratio        # sum of total drags (drag polars) over the sum alone, now: the fuel-flow ratio (NaN: no polar)
float64 predicted_formation_total_drag_ratio  # the same at the recommended offsets
uint32 evaluations                # trimmed solves the optimiser used for the recommendation
float64 cycle_time                # wall time of this cycle (its model, and the optimiser's step when inline), s
builtin_interfaces/Time recommendation_stamp  # header.stamp of the poses the recommendation was computed for (zero: none yet)
float64 recommendation_age        # header.stamp minus recommendation_stamp, s (NaN: no recommendation yet)
uint32 skipped_ticks              # ticks of rate_hz skipped before this cycle because a cycle overran
