"""Where the robot's head looks: takes the session's state and the child's skeleton, gives
head targets (the child while waiting, the tablet while demonstrating, ahead otherwise)."""
