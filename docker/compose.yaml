# Run from the repository root: docker compose -f docker/compose.yaml up --build
# Set ROBOT_URL and LAPTOP_IP (or put them in a .env file next to this one); see docs/pepper.md.
services:
  comptine:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: comptine:latest
    restart: unless-stopped
    ports:
      - "8000:8000"
    volumes:
      - ../data:/data
    environment:
      COMPTINE_ROBOT__TYPE: naoqi
      COMPTINE_ROBOT__URL: ${ROBOT_URL:-tcp://192.168.1.10:9559}
      # NAOqi 2.9 only (tcps://IP:9503): the robot's login.
      COMPTINE_ROBOT__USER: ${ROBOT_USER:-nao}
      COMPTINE_ROBOT__PASSWORD: ${ROBOT_PASSWORD:-}
      # Inside a container the server cannot guess the laptop's LAN address: the tablet needs it.
      COMPTINE_ROBOT__TABLET_BASE_URL: http://${LAPTOP_IP:-192.168.1.20}:8000
      COMPTINE_CAMERA: ${CAMERA:-naoqi}
      COMPTINE_DATA_DIR: /data
