# cdik's own type cdik_msgs/msg/ChainStatus (DDS type cdik_msgs::msg::dds_::ChainStatus_); mirrors no
# ROS package. Mirror of cdik's idl/cdik_msgs/msg/ChainStatus.idl, field for field (the IDL is the source).
# The collision state of one kinematic chain in one control cycle.

string chain                  # chain name from the configuration
float64 min_distance          # m, smallest distance over the chain's checked pairs
string closest_pair           # the two bodies at that smallest distance
bool constraints_active       # a distance constraint shaped this cycle's motion
uint32 contact_count          # pairs inside the activation distance
uint32 pgs_iterations         # projected Gauss-Seidel iterations used
float64 pgs_residual          # the solver's final residual
float64 min_self_distance     # m, smallest link-link distance (same or other chain)
string closest_self_pair      # the two bodies at that distance
bool target_valid             # a fresh, accepted operator target drove the chain this cycle
float64 position_error_m      # m, |p_target - p_tool| of the commanded tool pose, scene frame
float64 orientation_error_rad # rad, angle between the target and the commanded tool orientation
