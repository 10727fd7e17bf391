"""Access control: therapist accounts, login sessions, API tokens and the tablet's pairing.

Every control and data route requires a therapist (a login cookie or a bearer token); the
child's tablet holds only a pairing token, which lets it see the current picture and praise
and send nothing but what its page uses.
"""
