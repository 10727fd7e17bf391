"""Who may make a request or hold a socket: the credentials a request carries, the roles
applied to it (server/roles.py), and what a dashboard socket may see and keep. The account
logic they call is server/auth's."""
