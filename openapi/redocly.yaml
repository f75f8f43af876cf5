# Lint settings for openapi.yaml (`npm --prefix openapi run lint`).
extends:
  - recommended
rules:
  # The project has not chosen a license yet; do not invent one here.
  info-license: off
