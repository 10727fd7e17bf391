"""The game: sessions of one rhyme with one child. ``manager`` creates them, finds them,
routes the camera's observations and the devices' news to them, and lets one play at a
time; ``demo`` prepares a newcomer's first session. The rooms, in the order a line flows:

1. ``session/``: one session's state machine (its owner task, script, state, inbox of
   commands, timer), taking commands and observations and giving robot calls, events and
   trials.
2. ``prompting/``: how the robot asks and judges: the prompt ladder, attention, whether
   the child did the pose, how close they came, praise.
3. ``head/``: where the robot's head looks (the child, the tablet, ahead).
4. ``trials/``: the trial records and the writer thread that stores them.
"""
