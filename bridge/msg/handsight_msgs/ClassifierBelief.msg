# One classifier's output at one time: a probability per label, the label
# it decided on (empty while undecided), and how many windows voted.
std_msgs/Header header
# Which classifier, e.g. "object", "weight", "grasp_state".
string classifier
string[] labels
# One per label, summing to 1.
float32[] probabilities
# The decided label, or empty while the classifier has not decided.
string decision
# Probability of the decided label, 0 while undecided.
float32 confidence
# Windows that contributed to this belief.
uint32 window_count
# What the belief is about, so that it can be recomputed from the recorded
# frames: the contact (object candidate) and the push number at it (from 1;
# 0 for the bimanual verification grasp).
uint32 contact_id
uint32 push_index
# "single_hand" (one hand's push) or "verification" (both hands' grasp).
string stage
# The hands whose frames were classified: "left", "right", or both.
string[] hands
# First and last frame of the classified trajectory (the frames' stamps).
builtin_interfaces/Time start
builtin_interfaces/Time end
# The contact's belief after combining every push so far under the
# mission's evidence policy, and its probability (empty and 0 when the
# classifier has no such notion).
string combined_decision
float32 combined_confidence
