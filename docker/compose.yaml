# GraFT server beside an OpenAI-compatible model server. Runs on compose v2
# (`docker compose`) and on Debian's docker-compose 1.29:
#
#   docker compose -f docker/compose.yaml --profile gpu up   # vLLM serving Qwen2.5-VL (NVIDIA GPU)
#   docker compose -f docker/compose.yaml --profile cpu up   # the project's mock model, no GPU
#
# Each profile has its own GraFT service (`graft` beside vLLM, `graft-cpu`
# beside the mock), both from the same definition below: a service cannot
# wait for a model that only one profile starts. Either model service answers
# as http://model:8000/v1 on the compose network.
# GraFT listens on every interface of its container, so it needs inbound API
# keys: export GRAFT_API_KEYS=key1[,key2...] first (compose stops with a message
# otherwise) and send `Authorization: Bearer key1`. It is also published on
# loopback only; put a TLS-terminating proxy in front before exposing it.
# Scenes: graft.scene/1 or VSI-Bench meta files in docker/scenes (or GRAFT_SCENES_DIR)
# are loaded at start;
# `docker compose kill -s HUP graft` (or graft-cpu) reloads them. Live scene writes
# (PUT/DELETE /v1/scenes/{id}) need admin keys: export GRAFT_ADMIN_KEYS=admin1
# (unset: refused); they are kept in the live-scenes volume.
# GRAFT_IMAGE and GRAFT_MOCK_IMAGE name the images (built here when absent).

x-hardening: &hardening
  restart: unless-stopped
  read_only: true
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]

x-graft: &graft
  <<: *hardening
  image: ${GRAFT_IMAGE:-graft-server:0.1.0}
  build:
    context: ..
    dockerfile: docker/Dockerfile
    target: graft
  ports: ["127.0.0.1:${GRAFT_PORT:-8080}:8080"]
  volumes: ["${GRAFT_SCENES_DIR:-./scenes}:/scenes:ro", "live-scenes:/var/lib/graft/scenes"]
  command: ["--scenes", "/opt/graft/sample", "/scenes"]
  environment:
    GRAFT__MODEL__BASE_URL: http://model:8000/v1
    GRAFT__MODEL__MODEL: ${GRAFT_MODEL:-Qwen/Qwen2.5-VL-7B-Instruct}
    GRAFT__MODEL__DIALECT: vllm
    # Qwen2.5-VL's multimodal chat template has no tools section: vLLM takes
    # the tools and the model never sees them, so routing "model" asks for
    # its call in a JSON-in-text prompt. true for models whose template has one.
    GRAFT__MODEL__TOOL_CALLS: ${GRAFT_MODEL_TOOL_CALLS:-false}
    # Empty means no key (vLLM started without --api-key needs none).
    GRAFT_MODEL_API_KEY: ${GRAFT_MODEL_API_KEY:-}
    # Inbound keys, comma-separated: required (server.api_keys_env names it).
    GRAFT_API_KEYS: ${GRAFT_API_KEYS:?set GRAFT_API_KEYS to the comma-separated API keys clients will send}
    # Admin keys for scene writes and reload; empty: writes are refused.
    GRAFT_ADMIN_KEYS: ${GRAFT_ADMIN_KEYS:-}
  # On SIGTERM answers in flight finish; a model call may take model.timeout_s
  # (60 s by default), and compose would kill the server after 10 s.
  stop_grace_period: 75s
  # Here, not only in the image: compose 1.29 reads health from this file.
  healthcheck:
    test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8080/ready"]
    interval: 5s
    timeout: 3s
    retries: 3
    start_period: 30s

services:
  graft:
    <<: *graft
    profiles: ["gpu"]
    depends_on:
      vllm: {condition: service_healthy}

  graft-cpu:
    <<: *graft
    profiles: ["cpu"]
    depends_on:
      mock-model: {condition: service_healthy}

  vllm:
    profiles: ["gpu"]
    image: vllm/vllm-openai:v0.10.1.1
    restart: unless-stopped
    # JSON for --limit-mm-per-prompt (current vLLM refuses image=8); tool calls
    # need auto tool choice and the parser of the model's chat template (hermes
    # for Qwen2.5); a bounded context keeps the KV cache within one GPU.
    command:
      - --model
      - ${GRAFT_MODEL:-Qwen/Qwen2.5-VL-7B-Instruct}
      - --limit-mm-per-prompt
      - '{"image": 8}'
      - --max-model-len
      - "32768"
      - --enable-auto-tool-choice
      - --tool-call-parser
      - hermes
      - --host
      - 0.0.0.0
      - --port
      - "8000"
    environment:
      HF_TOKEN: ${HF_TOKEN:-}
    ipc: host
    volumes: ["${HF_HOME:-~/.cache/huggingface}:/root/.cache/huggingface"]
    healthcheck:
      test: ["CMD", "python3", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/health')"]
      interval: 15s
      timeout: 5s
      retries: 5
      start_period: 900s  # the first start downloads the weights
    networks:
      default:
        aliases: [model]
    deploy:
      resources:
        reservations:
          devices: [{driver: nvidia, count: 1, capabilities: [gpu]}]

  mock-model:
    <<: *hardening
    profiles: ["cpu"]
    image: ${GRAFT_MOCK_IMAGE:-graft-mock-model:0.1.0}
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: mock-model
    healthcheck:
      test: ["CMD", "curl", "-fsS", "http://127.0.0.1:8000/v1/models"]
      interval: 5s
      timeout: 3s
      retries: 3
    networks:
      default:
        aliases: [model]

volumes:
  live-scenes: {}
