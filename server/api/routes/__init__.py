"""The REST routes, the pages and the sockets, one module per resource.

:data:`PUBLIC` are served to anyone, each checking its own credential where it needs one (the
tablet's pairing token, the dashboard's login, the emergency stop's door); :data:`PROTECTED`
need a therapist (server/main.py puts the guards on them).
"""

from __future__ import annotations

from types import ModuleType

from server.api.routes import (
    access,
    children,
    devices,
    favicon,
    health,
    history,
    pages,
    people,
    personalise,
    plan,
    poses,
    programme,
    reports,
    rhymes,
    sessions,
    sharing,
    stop,
    tablet,
    words,
    ws,
)

PUBLIC: tuple[ModuleType, ...] = (health, access, tablet, ws, favicon, stop, words)
PROTECTED: tuple[ModuleType, ...] = (
    rhymes,
    poses,
    sessions,
    children,
    sharing,
    history,
    reports,
    programme,
    plan,
    personalise,
    devices,
    people,
    pages,
)
