"""What an account may do, by its role.

An ``admin`` runs the accounts, the tablet's pairing and erasure, and sees every child. A
``therapist`` sees the children they added and those shared with them by a grant. Anyone
with a credential may stop the robot and pause or stop the session playing: a stop only
makes things safer.

Kept free of heavy imports: the command line reads :data:`ROLES` for its choices.
"""

from __future__ import annotations

ROLES = ("admin", "therapist")
