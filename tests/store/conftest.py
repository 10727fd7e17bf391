"""Store fixtures: ``db_url`` (tests/conftest.py) gives a real SQLite file always, and the
PostgreSQL database COMPTINE_TEST_DATABASE_URL names when set."""
