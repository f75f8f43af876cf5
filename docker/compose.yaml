# GraFT server beside an OpenAI-compatible model server. Pick one model
# service; GraFT reaches it by service name. Scenes: put graft.scene/1 or
# VSI-Bench meta files in ./scenes and they are loaded at start.
services:
  graft:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    ports: ["8080:8080"]
    volumes: ["./scenes:/scenes:ro"]
    command: ["--scenes", "/opt/graft/sample", "/scenes"]
    environment:
      GRAFT_MODEL_API_KEY: ${GRAFT_MODEL_API_KEY:-}
    # The model endpoint comes from the config; override it by mounting your own:
    #   - ./graft.json:/etc/graft/graft.json:ro   with "base_url": "http://vllm:8000/v1"
    depends_on: [vllm]
  vllm:
    image: vllm/vllm-openai:latest
    command: ["--model", "Qwen/Qwen2.5-VL-7B-Instruct", "--limit-mm-per-prompt", "image=8"]
    deploy:
      resources:
        reservations:
          devices: [{driver: nvidia, count: 1, capabilities: [gpu]}]
