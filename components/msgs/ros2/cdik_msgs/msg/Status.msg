# cdik's own type cdik_msgs/msg/Status (DDS type cdik_msgs::msg::dds_::Status_); mirrors no ROS
# package. The node's state, timings and counters, published once per status period.
# Mirror of cdik's idl/cdik_msgs/msg/Status.idl, field for field (the IDL is the source).

# state values (constants are not on the wire, as in ROS)
uint8 STARTING=0
uint8 TRACKING=1
uint8 HOLDING=2
uint8 FAULT=3
uint8 STOPPED=4  # the last status, after the final zero-velocity command

std_msgs/Header header
uint8 state                          # STARTING 0, TRACKING 1, HOLDING 2, FAULT 3, STOPPED 4
ChainStatus[] chains
float64 ik_time_us                   # us, inverse kinematics in the last cycle
float64 cds_time_us                  # us, collision distance queries in the last cycle
float64 cycle_time_us                # us, the whole last cycle
uint64 cycle_count
uint64 overrun_count                 # cycles that took longer than their period
uint64 deadline_miss_count           # input deadlines missed
float64 map_age_s                    # s since the obstacle map in use was received
string last_rejected_input           # which input was refused last (empty: none yet)
string last_rejection_reason
uint64 command_deadline_miss_count   # offered deadline of the joint-command writer missed
uint64 rejected_input_count          # inputs refused since start-up (poses, maps, joint states)
float64 wakeup_jitter_p99_us         # us, loop wake-up lateness, 99th percentile since start-up
float64 wakeup_jitter_max_us         # us, its maximum since start-up
float64 publish_time_us              # us, the command write() of the last cycle
string step_status                   # the motion core's status of the last cycle ("ok", ...)
string hold_reason                   # why the node holds (empty while tracking)
# The last runtime parameter change the loop adopted (a set of any parameter service or the
# parameter topic): how soon after its receipt it took effect.
uint64 parameter_change              # its number: 1, 2, ... since start-up (0: start-up values)
uint64 parameter_received_cycle      # the loop cycle under way when the node received it
uint64 parameter_adopted_cycle       # the first cycle that ran with it
float64 parameter_adoption_delay_us  # us, from its receipt to its adoption by the loop
uint64 map_version                   # the dynamic obstacle map in use (1, 2, ...; 0: none yet)
bool map_stale                       # that map is older than the controller's obstacle_timeout
float64 map_write_to_use_ms          # ms from that map's header.stamp to the first cycle using it; -1: unknown
