"""The session's child among the people in view: takes each frame's people (and the game's
state), gives the child (or none) and what changed for the dashboard's alerts. Chosen once
at the start, never switched silently (``lock``); a newcomer is the child again only if
their size there fits (``body_match``); which way their head points (``facing``).
"""
