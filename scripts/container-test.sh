#!/usr/bin/env bash
# Runs the deployment files for real (scripts/test.sh runs this last):
#   1. renders deploy/k8s with `kubectl kustomize` and checks the rendered
#      objects for what the kubelet and the API server enforce;
#   2. builds the image's two targets from a clean copy of the sources (the
#      files git tracks or would track: no build tree, no local scenes), runs
#      docker/compose.yaml with the mock model and checks it through HTTP,
#      `docker exec` and a SIGTERM with answers in flight, then takes it down;
#      then the same stack with docker/compose.redis.yaml (a PUT stored in
#      Redis survives a restart of GraFT).
# Both halves are tests/deploy/container_test.py. A missing engine is set up
# where it can be: Debian's docker.io, docker-compose and debootstrap are
# installed when their commands are missing, dockerd is started when no
# engine answers (and stopped at the end), and debian:12-slim is made with
# debootstrap when no registry can give it. Whatever cannot run says so and
# is skipped; under CI=true a skip fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$PWD"
status=0
skip() {
  echo "container-test: skipped: $*"
  if [[ "${CI:-}" == true ]]; then status=1; fi
}
say() { echo "container-test: $* ($((SECONDS - started)) s)"; }
started=$SECONDS
graft_image=graft-server:container-test
mock_image=graft-mock-model:container-test

work="$(mktemp -d)"
dockerd_pid=""
cleanup() {
  if [[ -n "$dockerd_pid" ]]; then
    kill "$dockerd_pid" 2>/dev/null || true
    wait "$dockerd_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

# The Kubernetes checks read the server's effective settings from a build here.
server="${GRAFT_SERVER_BINARY:-build/server/graft-server}"
if ! command -v kubectl >/dev/null 2>&1; then
  skip "kubectl is absent: deploy/k8s is not rendered or checked"
elif [[ ! -x "$server" ]]; then
  skip "$server is not built (scripts/build.sh): deploy/k8s is not checked"
else
  python3 tests/deploy/container_test.py --repo "$repo" --server "$server" Kubernetes || status=1
  say "Kubernetes manifests checked"
fi

if command -v dpkg >/dev/null 2>&1; then scripts/install-deps.sh --container; fi
if ! docker info >/dev/null 2>&1 && command -v dockerd >/dev/null 2>&1 && (($(id -u) == 0)); then
  dockerd >"$work/dockerd.log" 2>&1 &
  dockerd_pid=$!
  for _ in $(seq 60); do
    docker info >/dev/null 2>&1 && break
    kill -0 "$dockerd_pid" 2>/dev/null || break
    sleep 0.5
  done
  docker info >/dev/null 2>&1 || tail -20 "$work/dockerd.log"
fi
if ! docker info >/dev/null 2>&1; then
  skip "no Docker engine answers \`docker info\` (and none could be started): the image and compose stack are not run"
  exit "$status"
fi
if docker compose version >/dev/null 2>&1; then
  compose="docker compose"
elif command -v docker-compose >/dev/null 2>&1; then
  compose="docker-compose"
else
  skip "neither \`docker compose\` nor docker-compose is installed: the compose stack is not run"
  exit "$status"
fi
say "engine up, compose: $($compose version | head -1)"

# The registry's image where one answers; else the same Debian release made locally.
if ! docker image inspect debian:12-slim >/dev/null 2>&1 && ! docker pull -q debian:12-slim >/dev/null 2>&1; then
  if ! command -v debootstrap >/dev/null 2>&1; then
    skip "debian:12-slim is absent and debootstrap is not installed: the image is not built"
    exit "$status"
  fi
  debootstrap --variant=minbase bookworm "$work/rootfs" >"$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log"; exit 1; }
  tar -C "$work/rootfs" -c . | docker import --change 'CMD ["bash"]' - debian:12-slim >/dev/null
  rm -rf "$work/rootfs"
  say "debian:12-slim made with debootstrap"
fi

if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  git ls-files -z --cached --others --exclude-standard |
    tar --null -T - --ignore-failed-read -cf "$work/context.tar" 2>/dev/null
else
  tar --exclude-vcs -cf "$work/context.tar" .
fi
for target in graft mock-model; do
  image=$graft_image
  [[ $target == mock-model ]] && image=$mock_image
  if ! docker build -f docker/Dockerfile --target "$target" -t "$image" - <"$work/context.tar" \
      >"$work/build-$target.log" 2>&1; then
    tail -40 "$work/build-$target.log"
    exit 1
  fi
  say "built $image"
done

python3 tests/deploy/container_test.py --repo "$repo" --compose "$compose" \
  --graft-image "$graft_image" --mock-image "$mock_image" ComposeStack SharedStoreStack || status=1
say "compose stacks checked (alone, and with the Redis scene store)"
exit "$status"
