"""One session's state machine: takes the therapist's commands, the camera's observations
and the devices' news (through its owner's inbox), gives robot calls (through the worker),
the ``state`` and other events, and trial records. ``engine.GameSession`` is its face."""
