# This expresses a transform from coordinate frame header.frame_id
# to the coordinate frame child_frame_id at the time of header.stamp
std_msgs/Header header
string child_frame_id
Transform transform
