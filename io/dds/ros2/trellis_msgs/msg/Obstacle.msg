# One obstacle (a disc), in the frame of the enclosing ObstacleArray's header.
uint32 id        # tracker id, stable across messages for the same obstacle
float64 x        # m
float64 y        # m
float64 vx       # m/s
float64 vy       # m/s
float64 radius   # m, the obstacle itself; the controller adds its safety margin
