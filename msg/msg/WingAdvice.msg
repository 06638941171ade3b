# The drag and the advice for one aircraft of the formation, one cycle.
#
# Offsets are from the leader's root quarter chord to this aircraft's, in
# metres, in the leader's flight-path frame: x aft along the flight path
# (downstream), y to the leader's right (starboard), z up. The drag
# ratio is C_D/C_D,s: the aircraft's induced drag in the formation over its
# induced drag alone, out of ground effect, at the same lift coefficient.
# The total-drag ratio adds the drag polar's parasite and viscous terms
# (wing.cd0, wing.k_viscous): at one speed thrust balances drag, so with an
# unchanged thrust-specific fuel consumption it is the fuel-flow ratio.
# Fields that could not be computed this cycle are NaN: the total-drag
# ones without a drag polar (wing.cd0 = 0), the sweet spot until the
# trailer's recommendation has settled (status OK).

# status values
uint8 STATUS_OK = 0               # advice converged inside the allowed region
uint8 STATUS_AT_BOUND = 1         # the optimum lies on a dy/dz bound
uint8 STATUS_TRUST_REGION = 2     # the optimum is further than one step: fly the correction, then re-advise
uint8 STATUS_INFEASIBLE = 3       # no offset meets the separation and roll limits
uint8 STATUS_NOT_CONVERGED = 4    # the optimiser failed to converge (stalled, or a numerical failure); the recommendation is its best point
uint8 STATUS_LEADER = 5           # the leader: no recommendation, its drag ratio only
uint8 STATUS_STALE = 6            # no pose within stale_timeout_s: left out of the model
uint8 STATUS_INVALID_INPUT = 7    # the latest input was rejected (see message): left out of the model
uint8 STATUS_NO_DATA = 8          # no pose received yet
uint8 STATUS_MODEL_FAILED = 9     # the model could not be solved for this geometry (see message)
uint8 STATUS_SETTLING = 10        # the optimiser is still moving the recommendation, as it does while the formation moves: fly it (message: its last step)
uint8 STATUS_WAITING = 11         # nothing to advise yet: waiting for the leader's pose, or for the optimiser's first recommendation (see message)

string id                         # aircraft id, as in the parameters
uint8 status
string message                    # why, when status is not OK or LEADER; else empty

float64 drag_ratio                # C_D/C_D,s where the aircraft is now (trimmed)
float64 cl                        # lift coefficient (trimmed)
float64 alpha_deg                 # trimmed angle of attack of the main surface, degrees
float64 roll_moment               # rolling-moment coefficient C_l (positive right wing down)
float64 height                    # height above ground used, m (NaN: out of ground effect)
float64 input_age                 # age of the pose used, s

float64 dx                        # current offset to the leader, m
float64 dy
float64 dz
float64 recommended_dy            # recommended offset, m (dx is held)
float64 recommended_dz
float64 correction_dy             # recommended minus current: the correction to fly, m
float64 correction_dz
float64 predicted_drag_ratio      # C_D/C_D,s predicted at the recommended offset
float64 aileron_deg               # roll-trim aileron where it is now, degrees, starboard trailing edge down (0 unless model.trim is lift_and_roll)
float64 total_drag_ratio          # total drag (C_D0 + k C_L^2 + C_Di) over the same alone, now: the fuel-flow ratio
float64 predicted_total_drag_ratio  # the same at the recommended offset
float64 predicted_fuel_saving     # 1 - predicted_total_drag_ratio: the fuel-flow saving at the recommended offset, a fraction
float64 sweet_spot_angle          # the sweet spot's long axis, from +y towards +z, rad
float64 sweet_spot_90_long        # semi-axes of the region around the recommendation that keeps 90 % of the saving, m (local quadratic model)
float64 sweet_spot_90_short
float64 sweet_spot_50_long        # the same for 50 % of the saving, m
float64 sweet_spot_50_short
