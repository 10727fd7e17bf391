"""Pose recognition: takes the child's skeleton each frame, gives the pose or movement held
(``recogniser``: the static classifier and the movement recognisers together), how long it
has been held (``hysteresis``) and how close it is to the line's target (``similarity``).
The classifier's features, training and evaluation live here too.
"""
