"""The robot and its world: the sensor interface (the wall policies see), gaps, the gap
navigation tree, the ground truth, the world that moves the robot, events and the simulator."""
