# Obstacles seen by the robot. A larger array is refused by trellis writers and dropped by trellis readers.
uint32 MAX_OBSTACLES=64

std_msgs/Header header
Obstacle[<=64] obstacles
