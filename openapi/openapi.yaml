openapi: 3.1.0
info:
  title: GraFT server
  version: 0.1.0
  summary: 3D scene graphs and the GraFT symbolic tools over HTTP/JSON.
  description: |
    GraFT answers spatial questions over 3D scene graphs (paper: "GraFT"). The
    server loads scene graphs once (native `graft.scene/1` files, see
    `scene.schema.json`, or VSI-Bench meta files) and serves them read-only.

    Loading happens in the background after the port opens: `GET /health` is
    200 at once, `GET /ready` and every scene route answer 503 until loading
    is done.

    Every error has one shape (`Error`), OpenAI style, with the HTTP status
    repeated in `error.code`. A path that exists under other methods answers
    405 with an `Allow` header; an unknown path answers 404; a body over the
    configured limit answers 413; an unexpected failure answers 500
    `server_error`.

    HTTP framing is checked before any body byte is read, on every route:
    a malformed or ambiguous frame (a non-numeric or repeated
    Content-Length, both Content-Length and Transfer-Encoding, a transfer
    coding other than `chunked`, a bare CR or LF, obs-folded headers, no or
    two `Host` headers, a request not in full within
    `server.read_timeout_s`) answers 400 `invalid_request_error`; more
    header fields than `server.max_header_count` or a head longer than
    `server.max_header_bytes` answers 431 `header_fields_too_large_error`;
    a body over `server.body_limit_bytes`, on the wire or after gzip
    decoding, answers 413 `payload_too_large`. A body must be JSON
    (`application/json` or any `*/*+json` media type) with
    `Content-Encoding` `identity` or `gzip`: anything else answers 415
    `unsupported_media_type_error`. Each of these refusals is sent with
    `Connection: close`, and the bytes after it are never read as another
    request. A POST with neither Content-Length nor Transfer-Encoding has
    an empty body (`{}`).

    Every JSON document that enters is bounded before any value is built,
    by the config section `limits` (one set per origin, each with
    `max_depth`, `max_string_bytes`, `max_array_items` and
    `max_object_members`): `limits.request_json` bounds request bodies
    (defaults: depth 64, strings 65,536 bytes, arrays 10,000 items, objects
    1,000 members), `limits.model_json` the model's replies and tool-call
    arguments, `limits.scene_json` scene files. A request body over one of
    them, with a syntax error, `NaN`/`Infinity`, an overflowing number
    (`1e400`) or an integer out of its field's range (never narrowed) is
    refused with 400 `invalid_request_error`; a model reply that breaks them
    is a 502 `upstream_error`.

    A refused request value is named by its JSON pointer (RFC 6901) into
    the request body in `error.details.field` - `/params/d_max`,
    `/options/2`, `/classes/0`, or the empty string for the body itself -
    and the message names the same pointer
    (`/params/d_max: must be a number, got string`; a tool's message first
    names the tool). `null` for an optional field means the field is absent.

    Access. When inbound API keys are configured (`server.api_keys_env`,
    `server.api_keys_file`), every route but `GET /health`, `GET /ready` and
    OPTIONS needs `Authorization: Bearer <key>`: without it, with another
    scheme or a wrong key the reply is 401 `authentication_error` with
    `WWW-Authenticate: Bearer`. A `Host` header not in `server.allowed_hosts`
    is a 400 `invalid_request_error` (`HostNotAllowed`; `/health` and
    `/ready` are exempt, probes use the pod's address). OPTIONS on any
    documented path answers 204 with `Allow`, plus the CORS preflight
    headers for an origin listed in `server.cors_allowed_origins`; every
    reply to a listed origin carries `Access-Control-Allow-Origin` and
    exposes `X-Request-Id` and `Retry-After`. CORS is off by default. Model
    routes cannot be reached by a "simple" cross-origin request: a body must
    be JSON (415 otherwise), which browsers only send after a preflight.

    Request ids. Every reply, errors included, carries `X-Request-Id`: the
    client's own when it is 1 to 128 bytes of visible ASCII, else a
    generated 32-hex-digit id. It is written in the access log line and sent
    with every model call the request makes.

    Class names in tool arguments match case-insensitively, with spaces,
    underscores and simple plurals folded, plus the configured synonym table
    (e.g. "couch" -> "sofa").
servers:
  - url: http://127.0.0.1:8080
    description: The default of config/graft.json.
# A key when keys are configured, none otherwise.
security:
  - {}
  - apiKey: []
tags:
  - name: health
    description: Liveness, readiness and metrics.
  - name: scenes
    description: The loaded scene graphs.
  - name: tools
    description: The five symbolic tools (count, size, distance, proximity, room).
  - name: bev
    description: Task-conditioned, heading-aligned bird's-eye views (relative direction, route planning).
  - name: ego
    description: Egocentric frames - ranked by how clearly they show objects, and appearance order.
  - name: answer
    description: Orchestration - a question in, one module's evidence, an answer out.
  - name: openai
    description: OpenAI's models and chat completions API over the scenes (graft/<scene_id>), for OpenAI SDKs and chat UIs.
  - name: mcp
    description: The same operations as Model Context Protocol tools (Streamable HTTP transport).
  - name: inspector
    description: The web inspector page and this description, built into the server.

paths:
  /health:
    get:
      tags: [health]
      operationId: getHealth
      security: []
      summary: The process is up.
      description: Always 200 while the server runs, also while scenes load.
      responses:
        '200':
          description: Alive.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
              example:
                status: ok
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [health]
      operationId: preflightGetHealth
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/OtherError'
        default:
          $ref: '#/components/responses/OtherError'

  /ready:
    get:
      tags: [health]
      operationId: getReady
      security: []
      summary: Scenes are loaded (and, with model.check_ready, the model server serves model.model).
      responses:
        '200':
          description: Loading is done (some files may have failed; see `GET /v1/scenes`).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Ready'
              example:
                failed: 0
                load_seconds: 0.015
                scenes: 1
                status: ready
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [health]
      operationId: preflightGetReady
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/OtherError'
        default:
          $ref: '#/components/responses/OtherError'

  /metrics:
    get:
      tags: [health]
      operationId: getMetrics
      summary: The server's metrics in the Prometheus text exposition format 0.0.4.
      description: |
        Requests by route pattern and status (`graft_http_requests_total`),
        latency histograms per route (`graft_http_request_duration_seconds`),
        model calls by outcome (`graft_model_calls_total`: ok, timeout,
        upstream_error, rate_limited, invalid_request, error) with their
        duration by outcome (`graft_model_call_duration_seconds`), model calls in flight
        and queued at the gate (`graft_model_calls_in_flight`,
        `graft_model_calls_queued`), scenes loaded and failed
        (`graft_scenes_loaded`, `graft_scenes_failed`) and
        `graft_build_info{version}`. Labels hold route patterns, never raw
        paths, so their number is bounded. Needs the API key like every route
        but `/health` and `/ready` when keys are configured.
      responses:
        '200':
          description: The exposition text.
          content:
            text/plain:
              schema:
                type: string
              example: |
                # HELP graft_model_calls_queued Model calls waiting for a place (at most model.max_queue).
                # TYPE graft_model_calls_queued gauge
                graft_model_calls_queued 0
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [health]
      operationId: preflightGetMetrics
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes:
    get:
      tags: [scenes]
      operationId: listScenes
      summary: Loaded scenes, and the files that failed to load.
      responses:
        '200':
          description: Every loaded scene and every failure, with the file, JSON path and problem.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SceneList'
              example:
                failed: []
                load_seconds: 0.015
                scenes:
                - dataset: graft-scenegen
                  format: graft.scene/1
                  frames: 231
                  id: apartment
                  objects: 35
                  owner: file
                  perception: {setting: ground_truth}
                  rooms: 4
                  version: 1-5b0e7c2f9d41a683
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [scenes]
      operationId: preflightListScenes
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    get:
      tags: [scenes]
      operationId: getScene
      summary: One scene's rooms, classes with counts, and frame count.
      responses:
        '200':
          description: The scene.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SceneDetail'
              example:
                classes:
                - count: 1
                  instances: [armchair]
                  label: armchair
                - count: 1
                  instances: [bathtub]
                  label: bathtub
                dataset: graft-scenegen
                format: graft.scene/1
                frames: 231
                id: apartment
                objects: 35
                perception: {setting: ground_truth}
                scene_version: 1-5b0e7c2f9d41a683
                version: 1-5b0e7c2f9d41a683
                rooms:
                - floor_id: floor_0
                  id: living_room
                  label: living room
                - floor_id: floor_0
                  id: bedroom
                  label: bedroom
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    put:
      tags: [scenes]
      operationId: putScene
      summary: Create or replace a scene (admin).
      description: |
        The body is one scene in any format the loader reads: a JSON document
        (graft.scene/1, VSI-Bench meta holding one scene, a Spark-DSG graph)
        or, for formats made of folders (a manifest with its frames, a
        ScanNet export, a `.house` file), a tar archive (`Content-Type:
        application/x-tar`) with exactly one scene file at its top level.
        The scene is validated completely before it is visible; then it
        replaces the old version atomically: a request that started on the
        old version finishes on it, every request that starts after sees the
        new one. The path names the scene, whatever id the document gives.
        The scene belongs to the API (reloads leave it alone). Admin key
        only; body within `server.admin_body_limit_bytes` and
        `live.max_scene_bytes`.
      security:
        - adminKey: []
      parameters:
        - $ref: '#/components/parameters/TakeOver'
        - $ref: '#/components/parameters/IfMatch'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              description: A scene document (graft.scene/1, VSI-Bench meta with one scene, or Spark-DSG JSON).
          application/x-tar:
            schema:
              type: string
              format: binary
      responses:
        '200':
          description: The scene was replaced.
          headers:
            X-Graft-Scene-Version:
              $ref: '#/components/headers/SceneVersion'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SceneWritten'
        '201':
          description: The scene was created.
          headers:
            X-Graft-Scene-Version:
              $ref: '#/components/headers/SceneVersion'
            Location:
              description: The scene's URL.
              schema: {type: string}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SceneWritten'
              example:
                id: kitchen
                created: true
                owner: api
                format: graft.scene/1
                objects: 12
                rooms: 1
                frames: 0
                scene_version: 1-9f2c41d07ab35e18
        '400':
          description: |
            The loader refused the document: its message, with
            `details.file` (inside the upload), `details.field` (the JSON
            pointer) or `details.line`; nothing changed.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              example:
                error:
                  code: 400
                  type: invalid_request_error
                  message: "kitchen.json at /objects/0/box/extents/1: must be a number > 0"
                  details: {file: kitchen.json, field: /objects/0/box/extents/1}
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '409':
          $ref: '#/components/responses/Conflict'
        '412':
          $ref: '#/components/responses/PreconditionFailed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        '507':
          $ref: '#/components/responses/InsufficientStorage'
        default:
          $ref: '#/components/responses/OtherError'
    delete:
      tags: [scenes]
      operationId: deleteScene
      summary: Stop serving a scene (admin).
      description: |
        Requests already running on it finish; its memory and files are
        freed when the last one ends. A scene of a file needs
        `take_over=true` (a reload then does not bring it back).
      security:
        - adminKey: []
      parameters:
        - $ref: '#/components/parameters/TakeOver'
        - $ref: '#/components/parameters/IfMatch'
      responses:
        '200':
          description: Deleted; the version that was removed.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SceneDeleted'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '412':
          $ref: '#/components/responses/PreconditionFailed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [scenes]
      operationId: preflightGetScene
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/admin/reload:
    post:
      tags: [scenes]
      operationId: reloadScenes
      summary: Re-read the configured scene paths (admin; SIGHUP does the same).
      description: |
        Changed scenes (by content hash) are replaced by a new version, new
        ones added, ones no file lists any more removed; a file that fails
        is listed under `failed` and its scenes' previous versions keep
        serving. Scenes the API owns are left alone.
      security:
        - adminKey: []
      responses:
        '200':
          description: What the reload did.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ReloadReport'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [scenes]
      operationId: preflightReloadScenes
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/graph:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    get:
      tags: [scenes]
      operationId: getSceneGraph
      summary: The whole scene graph in the native format.
      description: |
        The scene as a `graft.scene/1` document, whatever format it was loaded
        from (VSI-Bench scenes come back as one room holding their objects).
      responses:
        '200':
          description: The scene graph.
          content:
            application/json:
              schema:
                $ref: './scene.schema.json'
              example:
                building:
                  box:
                    center: [5.0, 2.75, 1.3]
                    extents: [10.0, 5.5, 2.6]
                    rotation: [1.0, 0.0, 0.0, 0.0]
                  class: building
                  id: building_0
                dataset: graft-scenegen
                floors:
                - box:
                    center: [5.0, 2.75, 1.3]
                    extents: [10.0, 5.5, 2.6]
                    rotation: [1.0, 0.0, 0.0, 0.0]
                  building: building_0
                  class: floor
                  id: floor_0
                format: graft.scene/1
                frames:
                - image: frames/000000.png
                  index: 0
                  intrinsics:
                    cx: 160.0
                    cy: 120.0
                    fx: 265.0
                    fy: 265.0
                    height: 240
                    width: 320
                  timestamp: 0.0
                  world_from_cam:
                    rotation:
                    - [-0.323, 0.299, -0.898]
                    - [0.946, 0.097, -0.308]
                    - [-0.005, -0.949, -0.315]
                    translation: [3.407, 2.296, 1.449]
                objects:
                - attributes:
                    color: silver
                    material: metal
                  box:
                    center: [0.45, 5.1, 0.9]
                    extents: [0.7, 0.7, 1.8]
                    rotation: [0.0, 0.0, 0.0, 1.0]
                  class: refrigerator
                  id: fridge
                  normal: [-0.0, -1.0, 0.0]
                  room: living_room
                  visible_frames:
                  - 46
                  - 47
                  - 48
                  - 49
                  - 50
                  - 51
                  - 52
                  - 53
                  - 54
                  - 55
                  - 56
                  - 57
                  - 58
                  - 59
                  - 60
                  - 61
                  - 62
                  - 63
                  - 64
                  - 65
                  - 66
                  - 67
                  - 68
                  - 69
                  - 70
                  - 71
                  - 72
                  - 73
                  - 74
                  - 75
                  - 76
                  - 77
                  - 78
                  - 79
                  - 80
                  - 81
                  - 82
                  - 83
                  - 154
                  - 155
                rooms:
                - box:
                    center: [3.0, 2.75, 1.3]
                    extents: [6.0, 5.5, 2.6]
                    rotation: [1.0, 0.0, 0.0, 0.0]
                  class: living room
                  floor: floor_0
                  id: living_room
                  polygon:
                  - [0.0, 0.0]
                  - [6.0, 0.0]
                  - [6.0, 5.5]
                  - [0.0, 5.5]
                scene_id: apartment
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [scenes]
      operationId: preflightGetSceneGraph
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/tools:
    get:
      tags: [tools]
      operationId: listTools
      summary: The tools as OpenAI function definitions.
      description: |
        Ready to pass as the `tools` of a chat-completions request. A model's
        tool call is executed by posting its `arguments` to
        `/v1/scenes/{scene_id}/tools/{name}`.
      responses:
        '200':
          description: The five tool definitions.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ToolDefinitions'
              example:
                tools:
                - function:
                    description: 'Count object instances in the scene. Without ''class'': every class with its instance
                      count. With ''class'': that class''s count and instance ids.'
                    name: count
                    parameters:
                      additionalProperties: false
                      properties:
                        class:
                          description: Object class, e.g. "chair" (case, plurals and common synonyms are folded).
                          minLength: 1
                          type: string
                      required: []
                      type: object
                  type: function
                - function:
                    description: 'Size of one object from its 3D box: width, depth and height (box extents, metres) and
                      the longest of them. Name a class that has a single instance, or ...'
                    name: size
                    parameters:
                      additionalProperties: false
                      properties:
                        class:
                          description: Object class with exactly one instance.
                          minLength: 1
                          type: string
                        object_id:
                          description: Object id, e.g. from the count tool.
                          minLength: 1
                          type: string
                      required: []
                      type: object
                  type: function
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [tools]
      operationId: preflightListTools
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/tools/count:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [tools]
      operationId: runCount
      summary: Count instances, of every class or of one.
      description: An empty body counts every class. Counts are the source's declared counts when it gives them.
      requestBody:
        required: false
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/CountArguments'
      responses:
        '200':
          description: The counts.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CountCall'
              example:
                result:
                  classes:
                  - count: 5
                    instance_ids: [chair_1, chair_2]
                    label: chair
                scene_id: apartment
                tool: count
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [tools]
      operationId: preflightRunCount
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/tools/size:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [tools]
      operationId: runSize
      summary: Width, depth, height and longest side of one object.
      description: Give exactly one of `class` (a class with a single instance) and `object_id`.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/SizeArguments'
      responses:
        '200':
          description: The object's box extents in metres.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SizeCall'
              example:
                result:
                  depth: 0.9
                  height: 0.85
                  label: sofa
                  longest: 2.1
                  object_id: sofa
                  width: 2.1
                scene_id: apartment
                tool: size
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [tools]
      operationId: preflightRunSize
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/tools/distance:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [tools]
      operationId: runDistance
      summary: Surface-to-surface distance between two classes.
      description: |
        The exact minimum, over all instance pairs of the two classes, of the
        distance between their oriented boxes (0 when they touch or overlap),
        with the two closest points and the instance ids.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/DistanceArguments'
      responses:
        '200':
          description: The distance in metres.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/DistanceCall'
              example:
                result:
                  class_a: sofa
                  class_b: tv
                  distance: 4.81
                  object_a: sofa
                  object_b: tv
                  point_a: [0.95, 0.7, 0.501]
                  point_b: [5.76, 0.7, 0.501]
                scene_id: apartment
                tool: distance
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [tools]
      operationId: preflightRunDistance
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/tools/proximity:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [tools]
      operationId: runProximity
      summary: Candidates ranked by their distance to an anchor.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ProximityArguments'
      responses:
        '200':
          description: The ranking, nearest first.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ProximityCall'
              example:
                result:
                  anchor: sofa
                  farthest: tv
                  nearest: stove
                  ranking:
                  - candidate: stove
                    distance: 2.5
                    object_a: sofa
                    object_b: stove
                    point_a: [0.95, 2.35, 0.0]
                    point_b: [0.95, 4.85, 0.0]
                  - candidate: tv
                    distance: 4.81
                    object_a: sofa
                    object_b: tv
                    point_a: [0.95, 0.7, 0.501]
                    point_b: [5.76, 0.7, 0.501]
                scene_id: apartment
                tool: proximity
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [tools]
      operationId: preflightRunProximity
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/tools/room:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [tools]
      operationId: runRoom
      summary: Room width, depth, height and floor area.
      description: Without `room_id`, every room and their combined floor area.
      requestBody:
        required: false
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/RoomArguments'
      responses:
        '200':
          description: The room measurements.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RoomCall'
              example:
                result:
                  rooms:
                  - area_source: polygon
                    depth: 5.5
                    floor_area: 33.0
                    height: 2.6
                    label: living room
                    room_id: living_room
                    width: 6.0
                  total_floor_area: 33.0
                scene_id: apartment
                tool: room
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [tools]
      operationId: preflightRunRoom
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/bev/relative-direction:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [bev]
      operationId: renderRelativeDirectionBev
      summary: Heading-aligned BEV for a relative-direction question (paper Algorithm A1).
      description: |
        Renders the three roles (plus any `classes` asked for; `"*"` for the
        whole scene) top-down, rotated about the standing
        object so that standing -> facing points up (+y = forward, +x = right),
        with a dashed dark-blue arrow from the standing object to the target,
        and returns the textual key (observer-frame coordinates of every drawn
        instance), the transform used, and the deterministic reading: the angle
        counter-clockwise from (standing -> facing) to (standing -> target) and
        the VSI-Bench answers for the hard, medium and easy wordings.
        A role naming a class must name one object: a class with several
        distinct instances is a 400 listing their ids (pass an object id).
        Every key entry says where its label was drawn (`label_box`) and its
        footprint's pixel bounding box, so legibility can be checked without
        reading pixels.
        With `Accept: image/png` the response is the bare PNG.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/BevRelativeDirectionRequest'
            example: {standing: stove, facing: sofa, target: tv}
      responses:
        '200':
          description: The view, its key and reading; or the PNG alone.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/BevRelativeDirectionResult'
              example:
                image:
                  base64: iVBORw0KGgoAAAANSUhEUgAA
                  height: 480
                  media_type: image/png
                  png_bytes: 5896
                  width: 640
                instances:
                  facing: sofa
                  standing: stove
                  target: tv
                key:
                - color: '#f7a86f'
                  estimated: false
                  mark: 1
                  name: stove
                  object_id: stove
                  x: 0.0
                  y: 0.0
                  label: 1 stove
                  label_box: [476, 378, 526, 395]
                  footprint_box: [474, 397, 528, 451]
                  leader_line: false
                  covers_footprint: false
                - color: '#a599f7'
                  estimated: false
                  mark: 2
                  name: sofa
                  object_id: sofa
                  x: 0.0
                  y: 3.911
                  label: 2 sofa
                  label_box: [478, 22, 522, 39]
                  footprint_box: [452, 41, 549, 211]
                  leader_line: false
                  covers_footprint: false
                prompt: 'This is a top-down (bird''s-eye) view of the room, drawn with you at the anchor object. It is
                  aligned to your heading: your facing direction points UP, ...'
                reading:
                  angle_deg: 60.294
                  easy: left
                  hard: front-left
                  medium: left
                scene_id: apartment
                transform:
                  origin_pixel: [565.469, 341.493]
                  origin_world: [1.19, 5.15]
                  scale_px_per_m: 59.095
                  theta_deg: 190.161
                  theta_rad: 3.319
            image/png:
              schema:
                type: string
                contentMediaType: image/png
        '400':
          description: |
            Missing or mistyped field, unknown field, standing equal to facing
            (no heading), target at the standing position, a class with several
            distinct instances, or a canvas side outside [128, the configured maximum].
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              example:
                error:
                  code: 400
                  type: invalid_request_error
                  message: "'standing' and 'facing' are the same object ('stove_1'): there is no facing direction"
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [bev]
      operationId: preflightRenderRelativeDirectionBev
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/bev/route:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [bev]
      operationId: renderRouteBev
      summary: BEV, numbered marks and step list for a route (paper Algorithm A2).
      description: |
        Draws every object, numbered as marks in the order the route visits
        them, rotated about the start so the initial heading points up. The
        heading is start -> facing, or, when start and facing are the same
        object, against the start object's floor-plane normal; `back_to`
        reverses it ("with your back to the fridge"). Landmarks with several
        instances resolve to the combination minimising the walked length plus
        3 m for every leg that doubles back (a turn of 135 degrees or more) or
        goes nowhere. A landmark absent from the graph is never an error: it
        gets an estimated floor position (on the line between its resolved
        neighbours, or the centroid of the scene's objects), flagged
        `estimated`. The reading gives the signed turn before every leg (at the
        start and at each waypoint): |angle| >= 135 back, > 0 left, else right.
        Each mark's label sits in free space beside its footprint (or further
        out with a leader line), never over another label; `label_box`,
        `footprint_box`, `leader_line` and `covers_footprint` say where.
        With `Accept: image/png` the response is the bare PNG.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/BevRouteRequest'
            example: {start: refrigerator, facing: refrigerator, facing_mode: back_to, waypoints: [counter, chair, column], target: shelf}
      responses:
        '200':
          description: The view, marks, step list and turns; or the PNG alone.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/BevRouteResult'
              example:
                heading_source: start_normal_reversed
                image:
                  base64: iVBORw0KGgoAAAANSUhEUgAA
                  height: 480
                  media_type: image/png
                  png_bytes: 80786
                  width: 640
                marks:
                - color: '#f7a86f'
                  estimated: false
                  mark: 1
                  name: refrigerator
                  object_id: fridge
                  x: 0.0
                  y: 0.0
                  label: 1 refrigerator
                  label_box: [484, 428, 572, 445]
                  footprint_box: [581, 373, 626, 419]
                  leader_line: true
                  covers_footprint: false
                - color: '#a599f7'
                  estimated: false
                  mark: 2
                  name: sofa
                  object_id: sofa
                  x: -0.05
                  y: 3.8
                  label: 2 sofa
                  label_box: [581, 72, 625, 89]
                  footprint_box: [574, 91, 633, 224]
                  leader_line: false
                  covers_footprint: false
                prompt: You are a robot. This is a top-down (bird's-eye) view of the room, drawn with you at the anchor.
                  It is aligned to your heading, so your INITIAL facing ...
                reading:
                  turns:
                  - angle_deg: 0.754
                    at: refrigerator
                    at_mark: 1
                    turn: left
                  - angle_deg: 91.279
                    at: sofa
                    at_mark: 2
                    turn: left
                route_cost_m: 12.256
                scene_id: apartment
                steps:
                - estimated: false
                  mark: 2
                  name: sofa
                  step: 1
                  text: 'Step 1: Go forward to mark 2 (sofa) at (-0.05, 3.80).'
                  x: -0.05
                  y: 3.8
                - estimated: false
                  mark: 3
                  name: bed
                  step: 2
                  text: 'Step 2: Go forward to mark 3 (bed) at (-8.50, 3.50).'
                  x: -8.5
                  y: 3.5
                transform:
                  origin_pixel: [606.788, 390.491]
                  origin_world: [0.45, 5.1]
                  scale_px_per_m: 63.03
                  theta_deg: 180.0
                  theta_rad: 3.142
            image/png:
              schema:
                type: string
                contentMediaType: image/png
        '400':
          description: |
            Missing or mistyped start, facing or target (an empty route), an
            empty waypoint, an unknown field or facing_mode, a scene without
            objects, or a canvas side outside [128, the configured maximum].
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              example:
                error:
                  code: 400
                  type: invalid_request_error
                  message: "'target' is required"
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [bev]
      operationId: preflightRenderRouteBev
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/frames:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    get:
      tags: [ego]
      operationId: listFrames
      summary: The scene's posed frames, chronological, one page at a time.
      description: |
        Frame metadata as in the native format (index, timestamp,
        world_from_cam rotation rows and camera centre, intrinsics, image path
        relative to the scene file) plus each frame's `position` in the
        chronological list. An offset past the end gives an empty page.
      parameters:
        - name: offset
          in: query
          required: false
          description: First position of the page.
          schema: {type: integer, minimum: 0, default: 0}
        - name: limit
          in: query
          required: false
          description: Frames per page.
          schema: {$ref: '#/components/schemas/FramePageLimit'}
      responses:
        '200':
          description: One page of frames.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/FramePage'
              example:
                frames:
                - image: frames/000000.png
                  index: 0
                  intrinsics:
                    cx: 160.0
                    cy: 120.0
                    fx: 265.0
                    fy: 265.0
                    height: 240
                    width: 320
                  position: 0
                  timestamp: 0.0
                  world_from_cam:
                    rotation:
                    - [-0.323, 0.299, -0.898]
                    - [0.946, 0.097, -0.308]
                    - [-0.005, -0.949, -0.315]
                    translation: [3.407, 2.296, 1.449]
                limit: 1
                offset: 0
                scene_id: apartment
                total: 231
        '400':
          description: The scene has no posed frames, or offset / limit is not an integer in range.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              example:
                error:
                  code: 400
                  type: invalid_request_error
                  message: "scene 'test_studio' has no posed frames; frame retrieval and appearance order need them"
                  details: {scene_id: test_studio}
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    post:
      tags: [scenes]
      operationId: appendFrames
      summary: Append posed frames to a scene the API owns (admin).
      description: |
        `{"frames": [...]}` in the native format's frame shape (index,
        timestamp, world_from_cam, intrinsics, image), or a tar archive
        (`application/x-tar`) with that document as `frames.json` at its top
        and the images its frames name. The first new index must exceed the
        scene's last and timestamps must not go back. The result is a new
        version that shares the unchanged graph and frames with the old one
        (nothing is copied) and whose visible-frame sets are extended by the
        new frames alone; its hash chains the old one's with the appended
        frames. Images are stored in the scene's folder. A scene of a file is
        a 409: PUT it with `take_over=true` first.
      security:
        - adminKey: []
      parameters:
        - $ref: '#/components/parameters/IfMatch'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [frames]
              additionalProperties: false
              properties:
                frames:
                  type: array
                  minItems: 1
                  items: {type: object}
          application/x-tar:
            schema:
              type: string
              format: binary
      responses:
        '200':
          description: The new version.
          headers:
            X-Graft-Scene-Version:
              $ref: '#/components/headers/SceneVersion'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SceneWritten'
              example:
                id: stream
                created: false
                owner: api
                format: graft.scene/1
                objects: 7
                rooms: 2
                frames: 5
                appended: 3
                scene_version: 2-4e1d0a9c33b7f215
        '400':
          $ref: '#/components/responses/BadRequest'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '403':
          $ref: '#/components/responses/Forbidden'
        '404':
          $ref: '#/components/responses/NotFound'
        '409':
          $ref: '#/components/responses/Conflict'
        '412':
          $ref: '#/components/responses/PreconditionFailed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [ego]
      operationId: preflightListFrames
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/frames/{index}/image:
    parameters:
      - $ref: '#/components/parameters/SceneId'
      - name: index
        in: path
        required: true
        description: The frame's index (as in the frame list, not its position).
        schema: {type: integer, minimum: 0}
    get:
      tags: [ego]
      operationId: getFrameImage
      summary: The frame's image bytes.
      description: |
        Only files inside the scene file's folder are served: the image path
        is resolved through symlinks, and one that leaves the folder (`../`,
        an absolute path, a symlink out) is refused with 404
        (`details.reason: outside_scene_folder`) and logged on the server's
        stderr. The content type follows the file extension, in any case:
        `.png`, `.jpg`/`.jpeg`, `.webp` (the types a model server takes; the
        same reader supplies the frames `/v1/answer` sends to the model).
        Another type is refused with 404.
      responses:
        '200':
          description: The image.
          content:
            image/png:
              schema: {type: string, contentMediaType: image/png}
            image/jpeg:
              schema: {type: string, contentMediaType: image/jpeg}
            image/webp:
              schema: {type: string, contentMediaType: image/webp}
        '400':
          description: The index is not an integer, or the scene has no posed frames.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '404':
          description: |
            Unknown scene or frame, a missing image file (`details.reason:
            missing_file`), or a path outside the scene folder
            (`details.reason: outside_scene_folder`), or an image type that is
            not served.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              example:
                error:
                  code: 404
                  type: not_found_error
                  message: frame 2 image is not available
                  details: {scene_id: tricky, frame: 2, reason: outside_scene_folder, path: ../secret.png}
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [ego]
      operationId: preflightGetFrameImage
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/frames/rank:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [ego]
      operationId: rankFrames
      summary: Frames ranked by how clearly they show the targets (paper Eq. 1-5, Algorithm A3).
      description: |
        Targets are every instance of the given classes, or the given objects.
        A frame shows a target when at least `min_corners` of its 8 box
        corners are in front of the camera and inside the image, its centre
        is between `d_min` and `d_max` metres away, and the cosine between the
        optical axis and the direction to it is at least `cos_tau` (and the
        frame is in the object's visible-frame set, when the scene gives one).
        Its score is 1/max(d, 1) x max(0, 1 - |u - u0| / rho) x n/8, with u
        the projected centre (or the centroid of the in-image corners when the
        centre is outside the image) and rho the image half-diagonal. Frames
        rank by the number of targets shown, then the summed score; a frame
        within `dedup_window` positions of one already chosen is skipped; the
        top `k` are returned. When no frame shows any target, `k` uniformly
        spaced frames are returned with `fallback: true`. Defaults (paper
        Table A1) come from the `ego` section of the config.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/RankFramesRequest'
            example: {classes: [sofa], k: 2}
      responses:
        '200':
          description: The chosen frames, best first, with every score component per target.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/FrameRanking'
              example:
                candidate_frames: 20
                fallback: false
                frames:
                - image: frames/000000.png
                  index: 0
                  position: 0
                  rank: 1
                  score: 0.308
                  targets:
                  - cos_angle: 1.0
                    cov: 1.0
                    ctr: 0.998
                    d: 3.239
                    gate:
                      angle: true
                      corners: true
                      depth: true
                      listed: true
                    n: 8
                    object_id: sofa
                    pixel: [160.146, 120.434]
                    pixel_source: center
                    prox: 0.309
                    score: 0.308
                    visible: true
                  timestamp: 0.0
                  visible_count: 1
                  visible_targets: [sofa]
                params:
                  cos_tau: 0.5
                  d_max: 4.0
                  d_min: 0.5
                  dedup_window: 15
                  k: 1
                  min_corners: 2
                  visibility_threshold: 0.0
                scene_id: apartment
                targets:
                - class: sofa
                  label: sofa
                  object_id: sofa
                total_frames: 231
        '400':
          description: |
            Neither or both of classes and object_ids, an empty or mistyped
            list, k outside [1, the scene's frame count], an unknown or
            out-of-range parameter, an unknown field, or a scene without frames.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              example:
                error:
                  code: 400
                  type: invalid_request_error
                  message: "/params/d_max: must be greater than d_min"
                  details: {field: /params/d_max}
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [ego]
      operationId: preflightRankFrames
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/scenes/{scene_id}/appearance-order:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    post:
      tags: [ego]
      operationId: appearanceOrder
      summary: The order in which classes first appear in the walk (paper appendix, appearance order).
      description: |
        For each class, the first frame (chronologically) in which any of its
        instances scores above `visibility_threshold` (the score of
        rankFrames); classes are ordered by those frames. Classes first seen
        in the same frame share a rank and are marked `tied`; classes never
        seen come last with `seen: false` and are listed in `never_seen`.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/AppearanceOrderRequest'
            example: {classes: [bed, toilet, sofa]}
      responses:
        '200':
          description: The classes in order of first appearance.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AppearanceOrder'
              example:
                classes:
                - class: sofa
                  first_frame:
                    image: frames/000000.png
                    index: 0
                    position: 0
                    timestamp: 0.0
                  object_id: sofa
                  rank: 1
                  score: 0.308
                  seen: true
                  tied: false
                - class: toilet
                  first_frame:
                    image: frames/000104.png
                    index: 104
                    position: 104
                    timestamp: 26.0
                  object_id: toilet
                  rank: 2
                  score: 0.205
                  seen: true
                  tied: false
                has_ties: false
                never_seen: []
                order: [sofa, toilet]
                scene_id: apartment
        '400':
          description: An empty or mistyped class list, two names of the same class, a bad parameter, an unknown field, or a scene without frames.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [ego]
      operationId: preflightAppearanceOrder
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/answer:
    post:
      tags: [answer]
      operationId: answerQuestion
      summary: Answer a spatial question about a scene (paper Figure 1, right).
      description: |
        The question is parsed (family and roles against the scene's classes),
        routed to exactly one module - symbolic tools for counting, distances,
        sizes, room size and relative distance; the BEV for relative direction
        and route planning; egocentric frames for appearance order and visual
        questions - and that module's evidence is gathered.

        `backbone: rules` (default) answers deterministically where the
        geometry determines the answer: every role names an object of the
        graph, one instance where the answer depends on which (or a qualifier
        such as "closest to the door" picks one), and a route's heading comes
        from two distinct objects or a normal the scene gives. Otherwise it
        returns `needs_model: true`, the evidence, and `needs_model_reason`
        naming the role and the cause; it never guesses.
        `backbone: mllm` sends the evidence (BEV and frames as PNG/JPEG image
        parts, tool results as text) to the configured OpenAI-compatible model
        and normalises its reply to an option letter or a number.
        `routing: model` lets the model choose the one module call itself
        (OpenAI function calling; never chained). `method` selects the
        baselines (`serialized_graph`, `video`) or a single-module ablation
        (`tools`, `bev`, `ego`).

        For multiple choice `answer` is the option letter; for numeric
        questions a number in the benchmark's unit (metres, centimetres, m^2,
        count); null when a model is needed.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/AnswerRequest'
            example:
              scene_id: apartment
              question: "If I am standing by the sofa and facing the tv, is the stove to my front-left, front-right, back-left, or back-right?"
              options: [A. back-right, B. front-right, C. front-left, D. back-left]
      responses:
        '200':
          description: The answer, the module used and its evidence.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AnswerResult'
              example:
                answer: C
                answer_text: C. front-left
                backbone: rules
                evidence:
                  call:
                    arguments:
                      classes: [sofa, tv]
                      facing: tv
                      height: 480
                      standing: sofa
                      target: stove
                      width: 640
                    name: bev_relative_direction
                  images: 1
                  question:
                    family: object_rel_direction_hard
                    notes: []
                    options:
                    - direction: back-right
                      letter: A
                      text: back-right
                    - direction: front-right
                      letter: B
                      text: front-right
                    roles:
                      facing:
                        class: tv
                        class_keys: [tv]
                        head: tv
                        match: exact
                        phrase: the tv
                        resolved: true
                      standing:
                        class: sofa
                        class_keys: [sofa]
                        head: sofa
                        match: exact
                        phrase: the sofa
                        resolved: true
                      target:
                        class: stove
                        class_keys: [stove]
                        head: stove
                        match: exact
                        phrase: the stove
                        resolved: true
                  result:
                    image:
                      height: 480
                      png_bytes: 13407
                      width: 640
                    instances:
                      facing: tv
                      standing: sofa
                      target: stove
                    key:
                    - color: '#f7a86f'
                      estimated: false
                      mark: 1
                      name: sofa
                      object_id: sofa
                      x: 0.0
                      y: 0.0
                      label: 1 sofa
                      label_box: [408, 367, 452, 384]
                      footprint_box: [355, 386, 505, 451]
                      leader_line: false
                      covers_footprint: false
                    - color: '#a599f7'
                      estimated: false
                      mark: 2
                      name: tv
                      object_id: tv
                      x: 0.0
                      y: 5.3
                      label: 2 tv
                      label_box: [416, 22, 445, 39]
                      footprint_box: [387, 41, 473, 48]
                      leader_line: false
                      covers_footprint: false
                    prompt: 'This is a top-down (bird''s-eye) view of the room, drawn with you at the anchor object. It
                      is aligned to your heading: your facing direction points UP, ...'
                    reading:
                      angle_deg: 79.839
                      easy: left
                      hard: front-left
                      medium: left
                    transform:
                      origin_pixel: [430.829, 417.824]
                      origin_world: [0.5, 1.3]
                      scale_px_per_m: 71.503
                      theta_deg: 90.0
                      theta_rad: 1.571
                family: object_rel_direction_hard
                module: bev
                needs_model: false
                scene_id: apartment
                timings_ms:
                  evidence: 18.643
                  model: 0.0
                  parse: 0.353
                  total: 19.037
        '400':
          description: |
            A missing or mistyped field, an unknown field, an unknown backbone,
            routing or method, k out of range, `backbone: mllm` or
            `routing: model` with no model configured, or a module that cannot
            run on this scene (appearance order on a scene without frames).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '404':
          $ref: '#/components/responses/NotFound'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          description: The question matches no known question form, or a form lacks a part; the message says which.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '429':
          description: |
            The model is busy: `model.max_concurrent` calls are in flight and
            `model.max_queue` more wait for a place. Answered at once, never
            queued; `Retry-After` (and `details.retry_after_s`) estimates
            when the queue has room. Only requests that call the model
            (`backbone: mllm`, `routing: model`) can get it.
          headers:
            Retry-After:
              description: Seconds to wait before retrying.
              schema:
                type: integer
                minimum: 1
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              example:
                error:
                  code: 429
                  type: rate_limit_error
                  message: "the model is busy: 64 calls in flight (model.max_concurrent) and 64 waiting (model.max_queue); retry after 2 s"
                  details:
                    retry_after_s: 2
        '502':
          description: The model server is unreachable, failed, sent a malformed reply, or (routing model) chose no usable module call; the message names the endpoint.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '503':
          $ref: '#/components/responses/Unavailable'
        '504':
          description: The model did not answer within `model.timeout_s`, time spent waiting for a place among `model.max_concurrent` included.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [answer]
      operationId: preflightAnswerQuestion
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/models:
    get:
      tags: [openai]
      operationId: listModels
      summary: The scenes as OpenAI models, graft/<scene_id> (OpenAI's `GET /v1/models`).
      description: |
        One model per served scene, named `graft/<scene_id>`: the name to
        give `POST /v1/chat/completions`. `created` is when this server
        started; `graft` carries the scene id and its current version.
      responses:
        '200':
          description: The models.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelList'
              example:
                object: list
                data:
                  - {id: graft/apartment, object: model, created: 1766368800, owned_by: graft,
                     graft: {scene_id: apartment, scene_version: 1-ab12cd34ef567890}}
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [openai]
      operationId: preflightListModels
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/models/graft/{scene_id}:
    parameters:
      - $ref: '#/components/parameters/SceneId'
    get:
      tags: [openai]
      operationId: getModel
      summary: One scene as an OpenAI model (OpenAI's `GET /v1/models/{model}` for graft/<scene_id>).
      description: |
        The SDKs send the model name as one path segment, its slash escaped
        (`graft%2Fapartment`) or not; both reach this operation.
      responses:
        '200':
          description: The model.
          headers:
            X-Graft-Scene-Version:
              $ref: '#/components/headers/SceneVersion'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Model'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [openai]
      operationId: preflightGetModel
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /v1/chat/completions:
    post:
      tags: [openai]
      operationId: createChatCompletion
      summary: Ask a scene a question through OpenAI's chat completions API.
      description: |
        `POST /v1/answer` in OpenAI's shape, for OpenAI SDKs and chat UIs:
        `model` is `graft/<scene_id>` (`GET /v1/models` lists them), the text
        of the last `user` message is the question (earlier messages are not
        read: each question is answered on its own, from the scene's
        evidence), and the `graft` extension member takes what `/v1/answer`
        takes besides `scene_id` and `question` (`options`, `backbone`,
        `routing`, `method`, `k`, `include_evidence`), refused alike with the
        pointer under `/graft`. With the OpenAI Python SDK pass it as
        `extra_body={"graft": {...}}`; with the TypeScript SDK as a member of
        the request.

        The reply is a chat completion whose `choices[0].message.content` is
        the answer text (`answer_text` of `/v1/answer`; when the rules
        backbone needs a model, a sentence saying so with the reason), and
        whose `graft` member is the whole `/v1/answer` reply (the answer,
        module, evidence, model call and timings). `id` is `chatcmpl-`
        followed by the request's `X-Request-Id`; `usage` counts the
        answering model call's tokens (zeros for a rules answer).

        `stream: true` answers `text/event-stream` in OpenAI's chunk format
        (`ChatCompletionChunk` events, each `data: {...}` and a blank line):
        the role, then the content, then a chunk with `finish_reason: stop`
        and the `graft` member, then (with `stream_options.include_usage`) a
        chunk with empty `choices` and the `usage`, then `data: [DONE]`. The
        answer is made whole before the first chunk is sent (a model's reply
        becomes an option letter or a number only once it is complete), so
        the content comes as one delta. A request refused before answering
        gets the JSON error reply, as OpenAI's API does.

        Sampling members OpenAI clients send (`temperature`, `top_p`,
        `max_tokens`, `max_completion_tokens`, `presence_penalty`,
        `frequency_penalty`, `seed`, `stop`, `user`, `metadata`, `store`,
        `reasoning_effort`, `service_tier`) are accepted and not used: the
        model call is configured by the server's `model` section. Other
        members (`tools`, `response_format`, `logprobs`, ...) and `n` other
        than 1 are refused with 400, as are image, audio and file content
        parts in the question. Keys, host checks and errors are those of
        every route: the one error shape is OpenAI's.
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/ChatCompletionRequest'
            example:
              model: graft/apartment
              messages:
                - {role: user, content: "If I am standing by the sofa and facing the tv, is the stove to my front-left, front-right, back-left, or back-right?"}
              graft:
                options: [A. back-right, B. front-right, C. front-left, D. back-left]
      responses:
        '200':
          description: The answer as a chat completion, or its chunks when `stream` is true.
          headers:
            X-Graft-Scene-Version:
              $ref: '#/components/headers/SceneVersion'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ChatCompletion'
              example:
                id: chatcmpl-4bf92f3577b34da6a3ce929d0e0e4736
                object: chat.completion
                created: 1766368800
                model: graft/apartment
                choices:
                  - index: 0
                    message: {role: assistant, content: C. front-left, refusal: null}
                    logprobs: null
                    finish_reason: stop
                usage: {prompt_tokens: 0, completion_tokens: 0, total_tokens: 0}
                graft:
                  scene_id: apartment
                  scene_version: 1-ab12cd34ef567890
                  answer: C
                  answer_text: C. front-left
                  family: object_rel_direction_hard
                  module: bev
                  backbone: rules
                  needs_model: false
                  timings_ms: {parse: 0.353, evidence: 18.643, model: 0.0, total: 19.037}
            text/event-stream:
              schema:
                type: string
                description: |
                  Events `data: <ChatCompletionChunk as JSON>` each followed by
                  a blank line, closed by `data: [DONE]`.
              # What each event's data is (check_responses.mjs checks every event).
              x-event-data:
                type: object
                description: "One event of a streamed answer (`stream: true`)."
                required: [id, object, created, model, choices]
                properties:
                  id: {type: string}
                  object: {const: chat.completion.chunk}
                  created: {type: integer}
                  model: {type: string}
                  choices:
                    type: array
                    maxItems: 1
                    items:
                      type: object
                      required: [index, delta, finish_reason]
                      properties:
                        index: {const: 0}
                        delta:
                          type: object
                          properties:
                            role: {const: assistant}
                            content: {type: string}
                        logprobs: {type: 'null'}
                        finish_reason: {enum: [stop, null]}
                  usage:
                    description: With `stream_options.include_usage`, null but in the last chunk.
                    oneOf:
                      - $ref: '#/components/schemas/ChatUsage'
                      - type: 'null'
                  graft: {$ref: '#/components/schemas/ChatAnswer'}
        '400':
          description: |
            A missing or mistyped member, an unknown member, no `user`
            message, a question that is empty or not text, `n` other than 1,
            or what `/v1/answer` refuses in the `graft` member.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '401':
          $ref: '#/components/responses/Unauthorized'
        '404':
          description: The model is not `graft/<scene_id>`, or names no served scene.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
              example:
                error:
                  code: 404
                  type: not_found_error
                  message: "/model: model 'gpt-4o' is not served here; the models are graft/<scene_id>, listed by GET /v1/models"
                  details: {field: /model}
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '415':
          $ref: '#/components/responses/UnsupportedMediaType'
        '422':
          description: The question matches no known question form (as `/v1/answer`).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '429':
          description: The model is busy (as `/v1/answer`); `Retry-After` says when to retry.
          headers:
            Retry-After:
              description: Seconds to wait before retrying.
              schema: {type: integer, minimum: 1}
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '502':
          description: The model server failed or sent a malformed reply (as `/v1/answer`).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        '503':
          $ref: '#/components/responses/Unavailable'
        '504':
          description: The model did not answer within `model.timeout_s` (as `/v1/answer`).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Error'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [openai]
      operationId: preflightCreateChatCompletion
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/HostNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'

  /:
    get:
      tags: [inspector]
      security: []
      operationId: getInspector
      summary: The inspector, a single page over this API (scenes, BEVs, ranked frames, answers).
      description: |
        Served without a key; the page asks for one when the server requires
        keys and sends it as a bearer token from the browser. It loads only
        its own script and style (Content-Security-Policy `default-src 'self'`).
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: {type: string}
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [inspector]
      operationId: preflightGetInspector
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/OtherError'
        default:
          $ref: '#/components/responses/OtherError'

  /inspector/{file}:
    parameters:
      - name: file
        in: path
        required: true
        schema: {type: string, enum: [inspector.js, inspector.css]}
    get:
      tags: [inspector]
      security: []
      operationId: getInspectorFile
      summary: The inspector's script and style.
      responses:
        '200':
          description: The file.
          content:
            text/javascript:
              schema: {type: string}
            text/css:
              schema: {type: string}
        '404':
          $ref: '#/components/responses/NotFound'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [inspector]
      operationId: preflightGetInspectorFile
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/OtherError'
        default:
          $ref: '#/components/responses/OtherError'

  /openapi.yaml:
    get:
      tags: [inspector]
      security: []
      operationId: getOpenApi
      summary: This API description, as the server was built with it.
      responses:
        '200':
          description: OpenAPI 3.1 in YAML.
          content:
            application/yaml:
              schema: {type: string}
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [inspector]
      operationId: preflightGetOpenApi
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/OtherError'
        default:
          $ref: '#/components/responses/OtherError'

  /mcp:
    post:
      tags: [mcp]
      operationId: mcp
      summary: Model Context Protocol endpoint (JSON-RPC 2.0 over Streamable HTTP).
      description: |
        Protocol 2025-06-18 (2025-03-26 accepted in `initialize`). Methods:
        `initialize`, `notifications/initialized`, `ping`, `tools/list`,
        `tools/call`. Each tool is one of the REST operations here (list_scenes,
        describe_scene, count, size, distance, proximity, room,
        bev_relative_direction, bev_route, rank_frames, appearance_order,
        answer), its `inputSchema` that operation's request schema with
        `scene_id` as an argument; it runs through the same route, so a tool's
        failure is a result with `isError: true` and the route's message, and
        BEV renderings come back as `image` content (PNG) with the reply as
        text. Protocol errors are JSON-RPC errors: -32700 parse error (HTTP
        400), -32600 invalid request, -32601 unknown method, -32602 unknown
        tool or bad params. No session is kept (no `Mcp-Session-Id`) and the
        server starts no streams, so `GET /mcp` is 405.
      parameters:
        - name: MCP-Protocol-Version
          in: header
          required: false
          schema: {type: string, enum: ['2025-06-18', '2025-03-26']}
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/JsonRpcMessage'
            example: {jsonrpc: '2.0', id: 1, method: tools/call, params: {name: count, arguments: {scene_id: apartment, class: chair}}}
      responses:
        '200':
          description: The reply to a request. A batch (a JSON array, removed in 2025-06-18) is a 400 with JSON-RPC error -32600.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JsonRpcReply'
              example: {jsonrpc: '2.0', id: 1, result: {}}
        '202':
          description: Notifications or responses only; nothing to answer.
        '400':
          description: Not JSON (-32700), or an unsupported `MCP-Protocol-Version` (-32600).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JsonRpcReply'
              example: {jsonrpc: '2.0', id: null, error: {code: -32700, message: 'parse error: /: not valid JSON'}}
        '401':
          $ref: '#/components/responses/Unauthorized'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        default:
          $ref: '#/components/responses/OtherError'
    options:
      tags: [mcp]
      operationId: preflightMcp
      summary: The path's methods, and the CORS preflight answer for a listed origin.
      security: []
      responses:
        '204':
          $ref: '#/components/responses/Preflight'
        '400':
          $ref: '#/components/responses/OtherError'
        default:
          $ref: '#/components/responses/OtherError'

components:
  securitySchemes:
    adminKey:
      type: http
      scheme: bearer
      description: |
        An admin key (`server.admin_keys_env`, `server.admin_keys_file`):
        the only key the admin routes (scene writes, reload) accept. Checked
        from the request's head, before an upload's body is read.
    apiKey:
      type: http
      scheme: bearer
      description: |
        An inbound API key (`server.api_keys_env`, `server.api_keys_file`),
        required when any is configured; without keys (the default on a
        loopback bind) no header is needed.
  parameters:
    SceneId:
      name: scene_id
      in: path
      required: true
      description: A loaded scene's id; VSI-Bench scenes keep their own (`scene0207_02`, `41069025`).
      schema:
        type: string
        minLength: 1

    TakeOver:
      name: take_over
      in: query
      required: false
      description: |
        `true` to write a scene that belongs to its file (a configured scene
        path): it then belongs to the API, and reloads leave the id alone.
        Without it such a write is a 409.
      schema:
        type: boolean
        default: false
    IfMatch:
      name: If-Match
      in: header
      required: false
      description: |
        The version the writer last saw (`3-9f2c41d07ab35e18`, quoted or
        not), or `*` for any existing version: the write happens only if the
        scene is at that version, else 412 with the current one in
        `details.scene_version`.
      schema:
        type: string

  headers:
    SceneVersion:
      description: The version of the scene the reply was computed on (see the SceneVersion schema).
      schema:
        $ref: '#/components/schemas/SceneVersion'

  responses:
    Forbidden:
      description: |
        Scene writes are disabled: no admin keys are configured
        (`server.admin_keys_env`, `server.admin_keys_file`).
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 403
              type: permission_error
              message: "scene writes are disabled: no admin keys are configured (server.admin_keys_env, GRAFT_ADMIN_KEYS, or server.admin_keys_file)"
    Conflict:
      description: The scene belongs to its file (a configured scene path); send `take_over=true` to write it.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 409
              type: conflict_error
              message: "scene 'apartment' belongs to its file (a configured scene path): change the file and reload, or send take_over=true to make it the API's"
              details: {owner: file}
    PreconditionFailed:
      description: "`If-Match` names another version than the current one (or the scene does not exist)."
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 412
              type: precondition_failed_error
              message: "If-Match: scene 'kitchen' is at version 4-0c5e9a1b2d3f4e5a, not 3-9f2c41d07ab35e18"
              details: {scene_version: 4-0c5e9a1b2d3f4e5a}
    Unauthorized:
      description: |
        API keys are configured (`server.api_keys_env`, `server.api_keys_file`)
        and the request has no `Authorization: Bearer <key>` header, another
        scheme, or a key that is not one of them. Every route but `GET
        /health`, `GET /ready` and OPTIONS needs a key then.
      headers:
        WWW-Authenticate:
          description: The scheme to authenticate with.
          required: true
          schema:
            type: string
            example: Bearer realm="graft"
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 401
              type: authentication_error
              message: "an API key is required: send Authorization: Bearer <key>"
    Preflight:
      description: |
        The path exists. `Allow` lists its methods. For an origin listed in
        `server.cors_allowed_origins` and a preflight (with
        `Access-Control-Request-Method`), the reply also carries
        `Access-Control-Allow-Origin` (that origin),
        `Access-Control-Allow-Methods` (the path's methods),
        `Access-Control-Allow-Headers: Authorization, Content-Type,
        X-Request-Id` and `Access-Control-Max-Age: 600`; any other origin gets
        no CORS header. No API key is needed: browsers send preflights without
        credentials.
      headers:
        Allow:
          description: The methods the path accepts, comma-separated.
          required: true
          schema:
            type: string
            example: POST, OPTIONS
    HostNotAllowed:
      description: |
        The `Host` header (without its port) is not in `server.allowed_hosts`
        (on a loopback bind with an empty list: localhost, 127.0.0.1, [::1]):
        the defence against DNS rebinding. `details.host` repeats it.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 400
              type: invalid_request_error
              message: "Host 'rebound.example' is not one this server answers to (server.allowed_hosts: localhost, 127.0.0.1, [::1])"
              details: {host: rebound.example}
    BadRequest:
      description: |
        The body is not valid JSON, not a JSON object, or an argument is
        missing, of the wrong type, or ambiguous (a class with several
        instances where one is required; `details` lists the ids).
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 400
              type: invalid_request_error
              message: "tool 'distance': /class_b: is required"
              details: {tool: distance, field: /class_b}
    NotFound:
      description: Unknown scene, class, object, room or tool; the message names it and `details` lists what exists.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 404
              type: not_found_error
              message: "scene 'x' is not loaded"
    MethodNotAllowed:
      description: |
        The path exists, but not under this method: every path answers 405
        to the methods it does not document (HEAD is served as GET), listing
        the documented ones in the Allow header.
      headers:
        Allow:
          description: The methods the path accepts, comma-separated.
          required: true
          schema:
            type: string
            example: GET
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 405
              type: method_not_allowed_error
              message: method POST is not allowed on /health
    OtherError:
      description: |
        Any other refusal or failure, in the one error shape: 400
        `invalid_request_error` for a malformed or ambiguous HTTP frame or a
        request not in full within `server.read_timeout_s` (every route, GETs
        included); 431 `header_fields_too_large_error` for more than
        `server.max_header_count` header fields or a head longer than
        `server.max_header_bytes`; 500 `server_error` for an unexpected
        failure (the cause is logged on the server's stderr, never sent).
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 500
              type: server_error
              message: internal server error
    InsufficientStorage:
      description: |
        The data directory (`live.data_dir`) has no room for the upload;
        nothing changed.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 507
              type: insufficient_storage_error
              message: "no room for the upload in the data directory (live.data_dir)"
    PayloadTooLarge:
      description: |
        The body is larger than `server.body_limit_bytes`, counted on the
        wire and after gzip decoding (chunked or not); the connection closes.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 413
              type: payload_too_large
              message: request body is larger than the limit of 1048576 bytes (server.body_limit_bytes)
    UnsupportedMediaType:
      description: |
        The body is not JSON (`application/json` or `*/*+json`; form and
        text bodies included), or its `Content-Encoding` is not `identity`
        or `gzip`; the connection closes.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 415
              type: unsupported_media_type_error
              message: "a request body must be JSON (Content-Type: application/json), got 'application/x-www-form-urlencoded'"
    Unavailable:
      description: Scenes are still loading (or loading failed as a whole); retry when `GET /ready` is 200. A scene write with `live.store` "redis" while the store is unreachable is a 503 `store_unavailable_error` with `Retry-After`.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
          example:
            error:
              code: 503
              type: unavailable_error
              message: scenes are still loading; retry when GET /ready is 200

  schemas:
    Error:
      type: object
      required: [error]
      properties:
        error:
          type: object
          required: [code, type, message]
          properties:
            code:
              type: integer
              description: The HTTP status.
            type:
              type: string
              enum:
                - invalid_request_error
                - authentication_error
                - permission_error
                - not_found_error
                - method_not_allowed_error
                - conflict_error
                - precondition_failed_error
                - payload_too_large
                - unsupported_media_type_error
                - unprocessable_error
                - header_fields_too_large_error
                - rate_limit_error
                - server_error
                - insufficient_storage_error
                - upstream_error
                - upstream_timeout
                - unavailable_error
                - store_unavailable_error
            message:
              type: string
              description: What went wrong, naming the field, file or name at fault.
            details:
              type: object
              description: |
                Structured extras, e.g. the scene's classes for an unknown
                class. When one JSON value of the request was refused,
                `details.field` is its JSON pointer (RFC 6901) into the
                request body - `/params/k`, `/options/2`, `/classes/0`; the
                empty string for the body itself - and the message names
                that pointer.
                A refused query or path parameter is named in
                `details.parameter` instead (`offset`, `limit`, `index`).
                An `upstream_error`/`upstream_timeout` carries `endpoint`,
                `attempts`, `backoff_ms` (the waits before each retry) and,
                when the model server answered with an error status,
                `upstream_status`, `upstream_message`, `upstream_type` and
                `retry_after_ms`.
              additionalProperties: true
              properties:
                field:
                  type: string
                  description: JSON pointer (RFC 6901) of the refused request value.
                  pattern: '^(/([^~/]|~[01])*)*$'
                parameter:
                  type: string
                  description: Name of the refused query or path parameter.

    Health:
      type: object
      required: [status]
      properties:
        status:
          const: ok

    Ready:
      type: object
      required: [status, scenes, failed, load_seconds]
      properties:
        status:
          const: ready
        scenes:
          type: integer
          description: Scenes loaded.
        failed:
          type: integer
          description: Load failures (files, or scenes inside a multi-scene file).
        load_seconds:
          type: number
        model:
          type: string
          description: >-
            Present when `model.check_ready` is on: the configured model, which the model server's
            `GET <base_url>/models` lists. Until it does, this route is a 503 naming the cause.

    SceneFacts:
      type: object
      description: What the scene list and the scene detail both say about a scene.
      required: [id, version, format, dataset, objects, frames, perception]
      properties:
        id:
          type: string
        version:
          $ref: '#/components/schemas/SceneVersion'
        format:
          type: string
          description: The format the scene was loaded from.
          enum: [graft.scene/1, vsibench.meta, spark_dsg.json, mp3d.house, detections.mask3d, detections.mmdet3d]
        perception:
          $ref: '#/components/schemas/Perception'
        dataset:
          type: string
        objects:
          type: integer
          description: Object count.
        frames:
          type: integer
          description: Posed frame count.

    Perception:
      type: object
      description: |
        How the graph's objects were obtained, as the paper's tables tell
        runs apart: `ground_truth` (annotations) or `detected` (a
        detector's output through a manifest's `detections`).
      required: [setting]
      properties:
        setting:
          type: string
          enum: [ground_truth, detected]
        detector:
          type: string
          enum: [mask3d, mmdet3d]
        parameters:
          type: object
          description: |
            The label space, score threshold, NMS IoU, trim gap and room
            cell size used, and how many detections were read, dropped
            under the threshold, dropped as structure (wall, floor,
            ceiling), removed as duplicates, and kept as objects.
          additionalProperties: true

    SceneSummary:
      allOf:
        - $ref: '#/components/schemas/SceneFacts'
        - type: object
          required: [rooms]
          properties:
            rooms:
              type: integer
              description: Room count.
            owner:
              type: string
              enum: [file, api]
              description: |
                `file`: loaded from a configured scene path; only a reload
                changes it. `api`: created by PUT (or taken over); a reload
                leaves it alone. Given in the scene list.

    SceneVersion:
      type: string
      pattern: '^[0-9]+-[0-9a-f]{16}$'
      description: |
        `<counter>-<hash>`: the counter rises with every change of the scene
        id (1 at the first load) and is never reused while the server runs;
        the hash is 16 hex digits of a SHA-256 of the scene's content (its
        native document; an append of frames chains the previous hash with
        the frames appended). Every reply computed on a scene carries it, in
        the `X-Graft-Scene-Version` header and, for JSON, as `scene_version`.
      example: 3-9f2c41d07ab35e18

    SceneWritten:
      type: object
      required: [id, created, owner, format, objects, rooms, frames, scene_version]
      properties:
        id: {type: string}
        created:
          type: boolean
          description: true (201) when no version of the id was served before.
        owner: {type: string, enum: [api]}
        format: {type: string}
        objects: {type: integer}
        rooms: {type: integer}
        frames: {type: integer}
        appended:
          type: integer
          description: Frames the request appended (POST .../frames only).
        scene_version:
          $ref: '#/components/schemas/SceneVersion'

    SceneDeleted:
      type: object
      required: [id, deleted, scene_version]
      properties:
        id: {type: string}
        deleted: {type: boolean, enum: [true]}
        scene_version:
          $ref: '#/components/schemas/SceneVersion'

    ReloadReport:
      type: object
      required: [added, replaced, removed, unchanged, kept, skipped, failed, seconds]
      description: Scene ids by what the reload did to them.
      properties:
        added: {type: array, items: {type: string}}
        replaced:
          type: array
          items: {type: string}
          description: Their content changed (by hash); a new version serves.
        removed:
          type: array
          items: {type: string}
          description: No longer in any configured file.
        unchanged: {type: array, items: {type: string}}
        kept:
          type: array
          items: {type: string}
          description: Their file failed to load; the previous version keeps serving.
        skipped:
          type: array
          items: {type: string}
          description: A file lists them, but the API owns the id (PUT or take-over).
        failed:
          type: array
          items:
            $ref: '#/components/schemas/LoadFailure'
        seconds: {type: number}

    LoadFailure:
      type: object
      required: [file, json_path, problem]
      properties:
        file:
          type: string
        json_path:
          type: string
          description: JSON pointer of the offending value, e.g. `/objects/3/box/extents/1`; empty for file-level problems.
        line:
          type: integer
          description: 1-based line at fault in a text (non-JSON) scene file such as a Matterport3D `.house`; absent otherwise.
        problem:
          type: string

    SceneList:
      type: object
      required: [scenes, failed, load_seconds]
      properties:
        scenes:
          type: array
          items:
            $ref: '#/components/schemas/SceneSummary'
        failed:
          type: array
          items:
            $ref: '#/components/schemas/LoadFailure'
        load_seconds:
          type: number

    SceneDetail:
      description: The summary's facts, with `rooms` as the list of rooms (not their count) and the classes.
      allOf:
        - $ref: '#/components/schemas/SceneFacts'
        - type: object
          required: [rooms, classes]
          properties:
            rooms:
              type: array
              items:
                type: object
                required: [id, label, floor_id]
                properties:
                  id:
                    type: string
                  label:
                    type: string
                  floor_id:
                    type: string
                    description: Empty when the scene has no floors.
                  floor_area:
                    type: number
                    description: Given floor area (m²), when the source gives one.
            classes:
              type: array
              description: Every class, as the count tool counts it.
              items:
                type: object
                required: [label, count, instances]
                properties:
                  label:
                    type: string
                  count:
                    type: integer
                  instances:
                    type: array
                    items:
                      type: string

    ToolDefinitions:
      type: object
      required: [tools]
      properties:
        tools:
          type: array
          items:
            type: object
            required: [type, function]
            properties:
              type:
                const: function
              function:
                type: object
                required: [name, description, parameters]
                properties:
                  name:
                    type: string
                    enum: [count, size, distance, proximity, room]
                  description:
                    type: string
                  parameters:
                    type: object
                    description: JSON Schema of the arguments.

    ToolCall:
      type: object
      required: [scene_id, tool, result]
      properties:
        scene_id:
          type: string
        tool:
          type: string
        result:
          type: object

    CountCall:
      description: The count tool's reply.
      allOf:
        - $ref: '#/components/schemas/ToolCall'
        - properties:
            result:
              $ref: '#/components/schemas/CountResult'
    SizeCall:
      description: The size tool's reply.
      allOf:
        - $ref: '#/components/schemas/ToolCall'
        - properties:
            result:
              $ref: '#/components/schemas/SizeResult'
    DistanceCall:
      description: The distance tool's reply.
      allOf:
        - $ref: '#/components/schemas/ToolCall'
        - properties:
            result:
              $ref: '#/components/schemas/DistanceResult'
    ProximityCall:
      description: The proximity tool's reply.
      allOf:
        - $ref: '#/components/schemas/ToolCall'
        - properties:
            result:
              $ref: '#/components/schemas/ProximityResult'
    RoomCall:
      description: The room tool's reply.
      allOf:
        - $ref: '#/components/schemas/ToolCall'
        - properties:
            result:
              $ref: '#/components/schemas/RoomResult'

    ClassName:
      type: string
      minLength: 1
      description: An object class (folded for case, plurals and synonyms) or an object id.

    CountArguments:
      type: object
      additionalProperties: false
      properties:
        class:
          $ref: '#/components/schemas/ClassName'

    SizeArguments:
      type: object
      additionalProperties: false
      properties:
        class:
          $ref: '#/components/schemas/ClassName'
        object_id:
          type: string
          minLength: 1

    DistanceArguments:
      type: object
      additionalProperties: false
      required: [class_a, class_b]
      properties:
        class_a:
          $ref: '#/components/schemas/ClassName'
        class_b:
          $ref: '#/components/schemas/ClassName'

    ProximityArguments:
      type: object
      additionalProperties: false
      required: [anchor, candidates]
      properties:
        anchor:
          $ref: '#/components/schemas/ClassName'
        candidates:
          type: array
          minItems: 1
          items:
            $ref: '#/components/schemas/ClassName'

    RoomArguments:
      type: object
      additionalProperties: false
      properties:
        room_id:
          type: string
          minLength: 1

    Point:
      type: array
      minItems: 3
      maxItems: 3
      items:
        type: number

    CountResult:
      type: object
      required: [classes]
      properties:
        classes:
          type: array
          items:
            type: object
            required: [label, count, instance_ids]
            properties:
              label:
                type: string
              count:
                type: integer
              instance_ids:
                type: array
                items:
                  type: string

    SizeResult:
      type: object
      required: [object_id, label, width, depth, height, longest]
      properties:
        object_id:
          type: string
        label:
          type: string
        width:
          type: number
          description: Metres.
        depth:
          type: number
        height:
          type: number
        longest:
          type: number

    Closest:
      type: object
      required: [distance, object_a, object_b, point_a, point_b]
      properties:
        distance:
          type: number
          description: Metres, surface to surface; 0 on contact or overlap.
        object_a:
          type: string
        object_b:
          type: string
        point_a:
          $ref: '#/components/schemas/Point'
        point_b:
          $ref: '#/components/schemas/Point'

    DistanceResult:
      allOf:
        - $ref: '#/components/schemas/Closest'
        - type: object
          required: [class_a, class_b]
          properties:
            class_a:
              type: string
            class_b:
              type: string

    ProximityResult:
      type: object
      required: [anchor, ranking, nearest, farthest]
      properties:
        anchor:
          type: string
        ranking:
          type: array
          items:
            allOf:
              - $ref: '#/components/schemas/Closest'
              - type: object
                required: [candidate]
                properties:
                  candidate:
                    type: string
        nearest:
          type: string
        farthest:
          type: string

    RoomResult:
      type: object
      required: [rooms, total_floor_area]
      properties:
        rooms:
          type: array
          items:
            type: object
            required: [room_id, label, width, depth, height, floor_area, area_source]
            properties:
              room_id:
                type: string
              label:
                type: string
              width:
                type: number
              depth:
                type: number
              height:
                type: number
              floor_area:
                type: number
                description: Square metres.
              area_source:
                type: string
                enum: [given, polygon, box]
        total_floor_area:
          type: number

    # The server fills each maximum in from its config (bev.max_width, bev.max_height).
    BevCanvasWidth: {type: integer, minimum: 128, maximum: 2048, description: 'Pixels; at most `bev.max_width`, `bev.width` by default.'}
    BevCanvasHeight: {type: integer, minimum: 128, maximum: 2048, description: 'Pixels; at most `bev.max_height`, `bev.height` by default.'}

    BevRelativeDirectionRequest:
      type: object
      additionalProperties: false
      required: [standing, facing, target]
      properties:
        standing:
          $ref: '#/components/schemas/ClassName'
        facing:
          $ref: '#/components/schemas/ClassName'
        target:
          $ref: '#/components/schemas/ClassName'
        classes:
          type: array
          description: |
            Classes to draw besides the three roles. Absent or empty draws the
            three roles alone (the paper's selective view); `"*"` draws every
            object in the scene.
          items:
            $ref: '#/components/schemas/ClassName'
          example: [chair, table]
        width:
          $ref: '#/components/schemas/BevCanvasWidth'
        height:
          $ref: '#/components/schemas/BevCanvasHeight'

    BevRouteRequest:
      type: object
      additionalProperties: false
      required: [start, facing, target]
      properties:
        start:
          $ref: '#/components/schemas/ClassName'
        facing:
          $ref: '#/components/schemas/ClassName'
        facing_mode:
          type: string
          enum: [toward, back_to]
          default: toward
        waypoints:
          type: array
          description: Landmarks in walking order; names absent from the graph are estimated.
          items:
            type: string
            minLength: 1
        target:
          type: string
          minLength: 1
        width:
          $ref: '#/components/schemas/BevCanvasWidth'
        height:
          $ref: '#/components/schemas/BevCanvasHeight'

    BevImage:
      type: object
      required: [media_type, width, height, png_bytes, base64]
      properties:
        media_type:
          const: image/png
        width:
          type: integer
        height:
          type: integer
        png_bytes:
          type: integer
        base64:
          type: string
          contentEncoding: base64
          contentMediaType: image/png

    BevPixelBox:
      type: array
      description: |
        [x0, y0, x1, y1] in image pixels, half-open: columns x0 to x1 - 1 and
        rows y0 to y1 - 1, so boxes that only touch do not overlap.
      items: {type: integer}
      minItems: 4
      maxItems: 4

    BevMark:
      type: object
      required: [mark, name, x, y, color, estimated, label, label_box, footprint_box, leader_line, covers_footprint]
      properties:
        mark:
          type: integer
          minimum: 1
          description: The number drawn in the label "<mark> <name>".
        name:
          type: string
          description: Instance label ("chair#2"), or the landmark as asked when estimated.
        object_id:
          type: string
        x:
          type: number
          description: Observer frame, metres, +x = right.
        y:
          type: number
          description: Observer frame, metres, +y = forward (image up).
        color:
          type: string
          pattern: '^#[0-9a-f]{6}$'
          description: The mark's fill colour in the image.
        estimated:
          type: boolean
        estimate_note:
          type: string
        label:
          type: string
          description: |
            The text drawn: "<mark> <name>", or the mark number alone when the
            name had no room (the name is always in the key).
          example: 21 side table
        label_box:
          $ref: '#/components/schemas/BevPixelBox'
          description: |
            The label's white backing box; the text lies inside it. Labels never
            overlap one another. Font: Hershey simplex, digits 9 px tall.
        footprint_box:
          $ref: '#/components/schemas/BevPixelBox'
          description: Bounding box of the mark's drawn footprint (or an estimated landmark's diamond).
        leader_line:
          type: boolean
          description: The label sits further out, joined to its footprint by a thin grey line.
        covers_footprint:
          type: boolean
          description: |
            The label lies over a footprint: no free position was found within
            150 px of its own footprint.

    BevTransform:
      type: object
      description: observer = R(theta) (world_xy - origin_world); pixel = origin_pixel + scale (x, -y).
      required: [theta_rad, theta_deg, origin_world, scale_px_per_m, origin_pixel]
      properties:
        theta_rad:
          type: number
        theta_deg:
          type: number
        origin_world:
          type: array
          items: {type: number}
          minItems: 2
          maxItems: 2
        scale_px_per_m:
          type: number
        origin_pixel:
          type: array
          items: {type: number}
          minItems: 2
          maxItems: 2

    BevRelativeDirectionResult:
      type: object
      required: [scene_id, image, instances, key, transform, reading, prompt]
      properties:
        scene_id:
          type: string
        image:
          $ref: '#/components/schemas/BevImage'
        instances:
          type: object
          required: [standing, facing, target]
          properties:
            standing: {type: string}
            facing: {type: string}
            target: {type: string}
        key:
          type: array
          description: Marks 1, 2, 3 are standing, facing and target; then the other drawn instances in scene order.
          items:
            $ref: '#/components/schemas/BevMark'
        transform:
          $ref: '#/components/schemas/BevTransform'
        reading:
          type: object
          required: [angle_deg, hard, medium, easy]
          properties:
            angle_deg:
              type: number
              minimum: 0
              exclusiveMaximum: 360
            hard:
              enum: [front-left, back-left, back-right, front-right]
            medium:
              enum: [left, back, right]
            easy:
              enum: [left, right]
        prompt:
          type: string
          description: The instruction for a model plus the textual key (paper appendix).

    BevRouteResult:
      type: object
      required: [scene_id, image, marks, steps, heading_source, route_cost_m, transform, reading, prompt]
      properties:
        scene_id:
          type: string
        image:
          $ref: '#/components/schemas/BevImage'
        marks:
          type: array
          description: Route points in visiting order, then the facing landmark, then every other object.
          items:
            $ref: '#/components/schemas/BevMark'
        steps:
          type: array
          items:
            type: object
            required: [step, mark, name, x, y, estimated, text]
            properties:
              step: {type: integer}
              mark: {type: integer}
              name: {type: string}
              x: {type: number}
              y: {type: number}
              estimated: {type: boolean}
              text:
                type: string
                example: 'Step 1: Go forward to mark 2 (fireplace) at (0.00, 2.41).'
        heading_source:
          type: string
          enum: [start_to_facing, start_normal, away_from_scene_centroid, world_y,
                 start_to_facing_reversed, start_normal_reversed, away_from_scene_centroid_reversed, world_y_reversed]
        route_cost_m:
          type: number
          description: What landmark resolution minimised.
        transform:
          $ref: '#/components/schemas/BevTransform'
        reading:
          type: object
          required: [turns]
          properties:
            turns:
              type: array
              description: The turn before each leg, at the start and then at each waypoint.
              items:
                type: object
                required: [at_mark, at, angle_deg, turn]
                properties:
                  at_mark: {type: integer}
                  at: {type: string}
                  angle_deg:
                    type: number
                    description: Signed, counter-clockwise positive, (-180, 180].
                  turn:
                    enum: [left, right, back]
        prompt:
          type: string
    EgoParams:
      type: object
      description: Overrides of the egocentric defaults (paper Table A1; config section `ego`).
      additionalProperties: false
      properties:
        d_min: {type: number, minimum: 0, description: 'Nearest object centre distance, metres (0.5).'}
        d_max: {type: number, description: 'Farthest object centre distance, metres (4); above d_min.'}
        cos_tau: {type: number, minimum: -1, maximum: 1, description: 'Minimum cosine between optical axis and object direction (0.5).'}
        min_corners: {type: integer, minimum: 0, maximum: 8, description: 'Box corners required in the image (2).'}
        dedup_window: {type: integer, minimum: 0, maximum: 2147483647, description: 'Chronological positions around a chosen frame that are skipped (15).'}
        visibility_threshold: {type: number, minimum: 0, description: 'Appearance order counts a frame when the score exceeds this (0).'}
        k: {type: integer, minimum: 1, maximum: 2147483647, description: 'Frames returned (2).'}

    Frame:
      type: object
      required: [index, timestamp, world_from_cam, intrinsics, position]
      properties:
        index: {type: integer}
        position: {type: integer, description: 'Place in the chronological frame list.'}
        timestamp: {type: number, description: 'Seconds.'}
        world_from_cam:
          type: object
          required: [rotation, translation]
          properties:
            rotation:
              description: Rows of R (world_from_cam; the optical axis is its third column).
              type: array
              items: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
              minItems: 3
              maxItems: 3
            translation:
              description: The camera centre in world coordinates.
              type: array
              items: {type: number}
              minItems: 3
              maxItems: 3
        intrinsics:
          type: object
          required: [fx, fy, cx, cy, width, height]
          properties:
            fx: {type: number}
            fy: {type: number}
            cx: {type: number}
            cy: {type: number}
            width: {type: integer}
            height: {type: integer}
        image: {type: string, description: 'Path relative to the scene file''s folder.'}

    # The server fills the maximum in from the page reader's.
    FramePageLimit: {type: integer, minimum: 1, maximum: 1000, default: 100}

    FramePage:
      type: object
      required: [scene_id, total, offset, limit, frames]
      properties:
        scene_id: {type: string}
        total: {type: integer}
        offset: {type: integer}
        limit: {type: integer}
        frames:
          type: array
          items: {$ref: '#/components/schemas/Frame'}

    RankFramesRequest:
      type: object
      additionalProperties: false
      description: Exactly one of `classes` and `object_ids`.
      properties:
        classes:
          type: array
          items: {type: string, minLength: 1}
        object_ids:
          type: array
          items: {type: string, minLength: 1}
        k: {type: integer, minimum: 1, maximum: 1000000}
        params: {$ref: '#/components/schemas/EgoParams'}

    ViewScore:
      type: object
      description: One target in one frame, every term of Eq. (1)-(5).
      required: [object_id, visible, n, d, cos_angle, gate, prox, ctr, cov, score, pixel, pixel_source]
      properties:
        object_id: {type: string}
        visible: {type: boolean, description: 'The gate v.'}
        n: {type: integer, description: 'Corners in front of the camera and inside the image.'}
        d: {type: number, description: 'Camera centre to box centre, metres.'}
        cos_angle: {type: number}
        gate:
          type: object
          properties:
            corners: {type: boolean}
            depth: {type: boolean}
            angle: {type: boolean}
            listed: {type: boolean, description: 'In the object''s visible-frame set (true when the scene gives none).'}
        prox: {type: number}
        ctr: {type: number}
        cov: {type: number}
        score: {type: number}
        pixel:
          description: u, the pixel centrality is measured at; null when neither the centre nor a corner is in the image.
          oneOf:
            - {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            - {type: 'null'}
        pixel_source:
          oneOf:
            - {type: string, enum: [center, corner_centroid]}
            - {type: 'null'}

    FrameRanking:
      type: object
      required: [scene_id, targets, params, total_frames, candidate_frames, fallback, frames]
      properties:
        scene_id: {type: string}
        targets:
          type: array
          items:
            type: object
            properties:
              object_id: {type: string}
              class: {type: string}
              label: {type: string, description: 'As in the paper''s prompts: "chair#2".'}
        params: {$ref: '#/components/schemas/EgoParams'}
        total_frames: {type: integer}
        candidate_frames: {type: integer, description: 'Frames showing at least one target.'}
        fallback: {type: boolean, description: 'No frame showed a target; the frames are uniformly spaced.'}
        frames:
          type: array
          items:
            type: object
            required: [rank, index, position, timestamp, visible_count, score, visible_targets, targets]
            properties:
              rank: {type: integer}
              index: {type: integer}
              position: {type: integer}
              timestamp: {type: number}
              image: {type: string}
              visible_count: {type: integer, description: 'c_t.'}
              score: {type: number, description: 's_t, the summed score of the visible targets.'}
              visible_targets:
                type: array
                items: {type: string}
              targets:
                type: array
                items: {$ref: '#/components/schemas/ViewScore'}

    AppearanceOrderRequest:
      type: object
      required: [classes]
      additionalProperties: false
      properties:
        classes:
          type: array
          minItems: 1
          items: {type: string, minLength: 1}
        params: {$ref: '#/components/schemas/EgoParams'}

    AppearanceOrder:
      type: object
      required: [scene_id, order, classes, has_ties, never_seen]
      properties:
        scene_id: {type: string}
        order:
          description: The seen classes, first appearance first.
          type: array
          items: {type: string}
        classes:
          type: array
          items:
            type: object
            required: [class, seen, rank]
            properties:
              class: {type: string}
              seen: {type: boolean}
              rank:
                description: 1-based, shared by ties; null when never seen.
                oneOf:
                  - {type: integer}
                  - {type: 'null'}
              tied: {type: boolean}
              object_id: {type: string, description: 'The instance seen first.'}
              score: {type: number}
              first_frame:
                type: object
                properties:
                  index: {type: integer}
                  position: {type: integer}
                  timestamp: {type: number}
                  image: {type: string}
        has_ties: {type: boolean}
        never_seen:
          type: array
          items: {type: string}

    JsonRpcMessage:
      type: object
      required: [jsonrpc]
      properties:
        jsonrpc: {const: '2.0'}
        id: {type: [string, integer]}
        method: {type: string}
        params: {type: object}

    JsonRpcReply:
      type: object
      required: [jsonrpc, id]
      properties:
        jsonrpc: {const: '2.0'}
        id: {type: [string, integer, 'null']}
        result: {type: object}
        error:
          type: object
          required: [code, message]
          properties:
            code: {type: integer}
            message: {type: string}

    AnswerRequest:
      type: object
      required: [scene_id, question]
      additionalProperties: false
      properties:
        scene_id: {type: string, minLength: 1}
        question:
          type: string
          minLength: 1
          description: |
            The question. One longer than 4000 bytes (UTF-8 bytes, not
            characters) is answered 422, as not understood.
        options:
          type: array
          maxItems: 26
          items: {type: string, minLength: 1}
          description: |
            Multiple-choice options, "A. left" style (also "A) left", "(A)
            left", or a bare text that takes its position's letter). A blank
            option, a letter without text and a repeated letter are refused
            with 400.
        backbone: {type: string, enum: [rules, mllm], default: rules}
        routing: {type: string, enum: [rules, model], default: rules}
        method: {type: string, enum: [graft, serialized_graph, video, tools, bev, ego], default: graft}
        k: {type: integer, minimum: 1, maximum: 32, description: Egocentric frame budget (video baseline frame count).}
        include_evidence: {type: boolean, default: true}
    AnswerResult:
      type: object
      required: [scene_id, answer, answer_text, family, module, backbone, needs_model, timings_ms]
      properties:
        scene_id: {type: string}
        answer:
          description: Option letter, number, free text (open questions), or null when a model is needed.
          type: [string, number, 'null']
        answer_text: {type: string}
        family:
          type: string
          enum: [object_counting, object_abs_distance, object_size_estimation, room_size_estimation,
                 object_rel_distance, object_rel_direction_hard, object_rel_direction_medium,
                 object_rel_direction_easy, route_planning, obj_appearance_order, visual_attribute,
                 object_location, object_query]
        module: {type: string, enum: [tools, bev, ego, serialized_graph, video]}
        backbone: {type: string, enum: [rules, mllm]}
        needs_model: {type: boolean}
        needs_model_reason:
          type: string
          description: |
            Present when `needs_model` is true: the role and the cause, e.g.
            "start 'the door' is not in the scene graph", "landmark 'the table'
            matches 2 instances of 'table' (table_1, table_2) and nothing in the
            question tells them apart", or a heading taken from a surface normal
            the scene does not give (estimated at import).
        evidence:
          type: object
          description: The module call, its JSON result, the image count and the parsed question.
          properties:
            call:
              type: object
              properties:
                name: {type: string}
                arguments: {type: object}
            result: {type: object}
            images: {type: integer}
            question: {type: object}
        model:
          type: object
          properties:
            name: {type: string}
            raw_reply: {type: string}
            usage: {type: object}
            routing_call: {type: object}
        timings_ms:
          type: object
          required: [parse, evidence, model, total]
          properties:
            parse: {type: number}
            evidence: {type: number}
            model: {type: number}
            total: {type: number}
    Model:
      type: object
      required: [id, object, created, owned_by]
      properties:
        id: {type: string, pattern: '^graft/.+$'}
        object: {const: model}
        created: {type: integer, description: When this server started (Unix seconds).}
        owned_by: {const: graft}
        graft:
          type: object
          required: [scene_id, scene_version]
          properties:
            scene_id: {type: string}
            scene_version: {$ref: '#/components/schemas/SceneVersion'}
    ModelList:
      type: object
      required: [object, data]
      properties:
        object: {const: list}
        data:
          type: array
          items: {$ref: '#/components/schemas/Model'}
    ChatMessage:
      type: object
      required: [role]
      description: |
        Any message of a conversation. Only the last `user` message is read:
        its `content` must be a string or an array of `text` parts
        (`{type: text, text}`), and hold more than white space.
      properties:
        role: {type: string, minLength: 1}
        content:
          oneOf:
            - type: string
            - type: array
              items:
                type: object
                required: [type]
                properties:
                  type: {type: string}
                  text: {type: string}
            - type: 'null'
    ChatCompletionRequest:
      type: object
      required: [model, messages]
      additionalProperties: false
      properties:
        model: {type: string, pattern: '^graft/.+$', description: 'graft/<scene_id>, as GET /v1/models lists.'}
        messages:
          type: array
          minItems: 1
          items: {$ref: '#/components/schemas/ChatMessage'}
        stream: {type: boolean, default: false}
        stream_options:
          type: object
          additionalProperties: false
          properties:
            include_usage: {type: boolean, default: false}
        n: {type: integer, minimum: 1, maximum: 1, description: One answer per question.}
        graft:
          type: object
          additionalProperties: false
          description: The members of `AnswerRequest` besides `scene_id` and `question`.
          properties:
            options: {$ref: '#/components/schemas/AnswerRequest/properties/options'}
            backbone: {$ref: '#/components/schemas/AnswerRequest/properties/backbone'}
            routing: {$ref: '#/components/schemas/AnswerRequest/properties/routing'}
            method: {$ref: '#/components/schemas/AnswerRequest/properties/method'}
            k: {$ref: '#/components/schemas/AnswerRequest/properties/k'}
            include_evidence: {$ref: '#/components/schemas/AnswerRequest/properties/include_evidence'}
        temperature: {description: Accepted; not used.}
        top_p: {description: Accepted; not used.}
        max_tokens: {description: Accepted; not used.}
        max_completion_tokens: {description: Accepted; not used.}
        presence_penalty: {description: Accepted; not used.}
        frequency_penalty: {description: Accepted; not used.}
        seed: {description: Accepted; not used.}
        stop: {description: Accepted; not used.}
        user: {description: Accepted; not used.}
        metadata: {description: Accepted; not used.}
        store: {description: Accepted; not used.}
        reasoning_effort: {description: Accepted; not used.}
        service_tier: {description: Accepted; not used.}
    ChatUsage:
      type: object
      required: [prompt_tokens, completion_tokens, total_tokens]
      description: The answering model call's token counts; zeros for a rules answer.
      properties:
        prompt_tokens: {type: integer, minimum: 0}
        completion_tokens: {type: integer, minimum: 0}
        total_tokens: {type: integer, minimum: 0}
    ChatAnswer:
      description: The reply of `POST /v1/answer`, with the scene's version.
      allOf:
        - $ref: '#/components/schemas/AnswerResult'
        - type: object
          required: [scene_version]
          properties:
            scene_version: {$ref: '#/components/schemas/SceneVersion'}
    ChatCompletion:
      type: object
      required: [id, object, created, model, choices, usage, graft]
      properties:
        id: {type: string, description: '`chatcmpl-` and the X-Request-Id.'}
        object: {const: chat.completion}
        created: {type: integer}
        model: {type: string}
        choices:
          type: array
          minItems: 1
          maxItems: 1
          items:
            type: object
            required: [index, message, finish_reason]
            properties:
              index: {const: 0}
              message:
                type: object
                required: [role, content]
                properties:
                  role: {const: assistant}
                  content: {type: string}
                  refusal: {type: 'null'}
              logprobs: {type: 'null'}
              finish_reason: {const: stop}
        usage: {$ref: '#/components/schemas/ChatUsage'}
        graft: {$ref: '#/components/schemas/ChatAnswer'}
