"""What keeps the robot safe whatever drives it: the emergency stop's latch and the loop's
watchdog (stop.py), the envelope every motion must stay in (envelope.py) and the base's
measured heading and its bound (heading.py). It imports nothing of the robot, the game or the
web side (docs/design.md): they all import it.
"""
