"""The pose library's own types, below vision and the robot (docs/design.md). The library
itself (server/rhymes.py: rhymes, poses and gestures, loaded and validated) is to join it.
"""
