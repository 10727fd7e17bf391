# Comptine's server on a laptop next to the robot: docker compose -f docker/compose.yaml up
# Build from the repository root: docker build -f docker/Dockerfile -t comptine .
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    QI_LOG_LEVEL=error \
    COMPTINE_DATA_DIR=/data

# OpenCV (headless) still needs GLib at run time.
RUN apt-get update \
    && apt-get install -y --no-install-recommends libglib2.0-0 \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /app
# The runtime lock first (its own layer, rebuilt only when the lock changes): the versions CI
# tested, with the naoqi and postgres extras, each file checked against its hash.
COPY requirements/runtime.txt ./requirements/
RUN pip install --require-hashes --no-deps -r requirements/runtime.txt
COPY pyproject.toml README.md ./
COPY server ./server
COPY rhymes ./rhymes
COPY models ./models
COPY web ./web
# Editable, so the shipped rhymes, models and pages are found beside the package (server/paths.py);
# its dependencies are the lock's, installed above.
RUN pip install --no-deps --no-build-isolation -e '.[naoqi]' && pip check

RUN useradd --create-home comptine && mkdir -p /data && chown comptine /data
USER comptine
VOLUME ["/data"]
EXPOSE 8000

CMD ["comptine", "serve", "--host", "0.0.0.0"]
