"""The pages' side of the server: the WebSocket hub that carries the events to the dashboard
and the tablet, each page getting what its role and account may see (server/snapshot.py
says which fields of the state)."""
