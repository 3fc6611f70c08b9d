// Prints the registered DDS type name of PoseStamped using only cdik's installed headers and library.
#include <iostream>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"

int main() {
  geometry_msgs::msg::dds_::PoseStamped_PubSubType type;
  std::cout << type.getName() << '\n';
  return 0;
}
