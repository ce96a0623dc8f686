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
