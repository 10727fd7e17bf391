"""How the robot asks and judges, as clinicians prompt: takes the line, the child's
observations and the prompt rung, gives the next prompt, whether the child did the pose,
how close they came (and what to fix), and the praise."""
