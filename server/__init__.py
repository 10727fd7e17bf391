"""Comptine: a robot plays a nursery-rhyme imitation game with autistic children."""

__version__ = "0.1.0"
