# One behaviour-tree node changing status, as BehaviorTree.CPP's loggers
# report it.
uint8 IDLE=0
uint8 RUNNING=1
uint8 SUCCESS=2
uint8 FAILURE=3
uint8 SKIPPED=4

std_msgs/Header header
# The tree's ID and the node's unique ID within it.
string tree_id
uint16 node_uid
# The node's name (or its registration ID when unnamed) and its path.
string node_name
string node_path
uint8 previous_status
uint8 status
