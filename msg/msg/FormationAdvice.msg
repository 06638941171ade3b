# One cycle of formation_drag_node: the drag of every aircraft where it is
# now and where each trailing aircraft should fly to cut it.
#
# header.stamp is the stamp of the newest input used in this cycle;
# header.frame_id names the leader's flight-path frame the offsets are in.

std_msgs/Header header

uint8 OBJECTIVE_FORMATION = 0     # minimise the formation's total drag
uint8 OBJECTIVE_OWN = 1           # each trailer minimises its own drag

string leader_id
uint8 objective
WingAdvice[] wings                # every configured aircraft, leader first

float64 formation_drag_ratio              # sum of induced drags over the sum alone, now
float64 predicted_formation_drag_ratio    # the same at the recommended offsets
uint32 evaluations                # trimmed solves the optimiser used
float64 cycle_time                # wall time of this cycle's model and optimiser, s
