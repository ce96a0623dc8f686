# How a mission ended: written once, on topic /mission/outcome, when the
# mission stops.
uint8 SUCCEEDED=0
uint8 FAILED=1
uint8 ABORTED=2

std_msgs/Header header
# The mission's name from its configuration.
string mission
uint8 result
# Why, in a person's words: "object found and retrieved", "timeout after 120 s".
string reason
# Mission time from start to this outcome, s.
float64 duration_s
