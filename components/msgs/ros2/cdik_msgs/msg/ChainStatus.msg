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
# Why the tool does not follow (the core's tracking_monitor.hpp): "tracking", "blocked" (a link other
# than the tool's is held by a contact while the tool error stays over 2 cm) or "out of reach".
string condition
string blocking_pair          # while blocked: the two bodies of the contact that holds the chain
float64 beyond_reach_m        # m, how far the target lies outside the chain's reach bound (0: inside)
uint32 condition_episodes     # blocked / out-of-reach episodes of this chain since start-up
