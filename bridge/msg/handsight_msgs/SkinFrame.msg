# One hand's raw skin readings for one frame: one entry per cell, in the
# order of the hand's skin layout (cell poses are static and live in the
# layout, not here).
std_msgs/Header header
# Which hand: "left" or "right".
string hand
# Raw optical proximity output per cell, dimensionless, in [0, 1].
float64[] proximity_raw
# Calibrated distance to the surface along the cell normal per cell, m;
# NaN when nothing is detected within range.
float64[] distance_m
# The three sub-electrode forces per cell, N, compression positive; cell k
# occupies entries 3k, 3k+1, 3k+2.
float64[] forces_n
# False where the cell's data did not arrive this frame.
bool[] valid
