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

    Class names in tool arguments match case-insensitively, with spaces,
    underscores and simple plurals folded, plus the configured synonym table
    (e.g. "couch" -> "sofa").
servers:
  - url: http://127.0.0.1:8080
    description: The default of config/graft.json.
security: []
tags:
  - name: health
    description: Liveness and readiness.
  - name: scenes
    description: The loaded scene graphs.
  - name: tools
    description: The five symbolic tools (count, size, distance, proximity, room).

paths:
  /health:
    get:
      tags: [health]
      operationId: getHealth
      summary: The process is up.
      description: Always 200 while the server runs, also while scenes load.
      responses:
        '200':
          description: Alive.
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'

  /ready:
    get:
      tags: [health]
      operationId: getReady
      summary: Scenes are loaded.
      responses:
        '200':
          description: Loading is done (some files may have failed; see `GET /v1/scenes`).
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Ready'
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'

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
        '405':
          $ref: '#/components/responses/MethodNotAllowed'
        '503':
          $ref: '#/components/responses/Unavailable'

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
        '404':
          $ref: '#/components/responses/NotFound'
        '503':
          $ref: '#/components/responses/Unavailable'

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
        '404':
          $ref: '#/components/responses/NotFound'
        '503':
          $ref: '#/components/responses/Unavailable'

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
        '405':
          $ref: '#/components/responses/MethodNotAllowed'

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
                allOf:
                  - $ref: '#/components/schemas/ToolCall'
                  - properties:
                      result:
                        $ref: '#/components/schemas/CountResult'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/Unavailable'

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
                allOf:
                  - $ref: '#/components/schemas/ToolCall'
                  - properties:
                      result:
                        $ref: '#/components/schemas/SizeResult'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/Unavailable'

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
                allOf:
                  - $ref: '#/components/schemas/ToolCall'
                  - properties:
                      result:
                        $ref: '#/components/schemas/DistanceResult'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/Unavailable'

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
                allOf:
                  - $ref: '#/components/schemas/ToolCall'
                  - properties:
                      result:
                        $ref: '#/components/schemas/ProximityResult'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/Unavailable'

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
                allOf:
                  - $ref: '#/components/schemas/ToolCall'
                  - properties:
                      result:
                        $ref: '#/components/schemas/RoomResult'
        '400':
          $ref: '#/components/responses/BadRequest'
        '404':
          $ref: '#/components/responses/NotFound'
        '413':
          $ref: '#/components/responses/PayloadTooLarge'
        '503':
          $ref: '#/components/responses/Unavailable'

components:
  parameters:
    SceneId:
      name: scene_id
      in: path
      required: true
      description: A loaded scene's id; VSI-Bench scenes keep their own (`scene0207_02`, `41069025`).
      schema:
        type: string
        minLength: 1

  responses:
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
              message: "tool 'distance': argument 'class_a' must be a non-empty string"
              details: {tool: distance, field: class_a}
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
      description: The path exists under other methods, listed in the Allow header.
      headers:
        Allow:
          description: The methods the path accepts.
          schema:
            type: string
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    PayloadTooLarge:
      description: The body is larger than `server.body_limit_bytes`.
      content:
        application/json:
          schema:
            $ref: '#/components/schemas/Error'
    Unavailable:
      description: Scenes are still loading (or loading failed as a whole); retry when `GET /ready` is 200.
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
                - not_found_error
                - method_not_allowed_error
                - payload_too_large
                - unprocessable_error
                - server_error
                - upstream_error
                - upstream_timeout
                - unavailable_error
            message:
              type: string
              description: What went wrong, naming the field, file or name at fault.
            details:
              description: Structured extras, e.g. the scene's classes for an unknown class.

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

    SceneSummary:
      type: object
      required: [id, format, dataset, objects, rooms, frames]
      properties:
        id:
          type: string
        format:
          type: string
          description: The format the scene was loaded from.
          enum: [graft.scene/1, vsibench.meta]
        dataset:
          type: string
        objects:
          type: integer
        rooms:
          type: integer
        frames:
          type: integer

    LoadFailure:
      type: object
      required: [file, json_path, problem]
      properties:
        file:
          type: string
        json_path:
          type: string
          description: JSON pointer of the offending value, e.g. `/objects/3/box/extents/1`; empty for file-level problems.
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
      allOf:
        - $ref: '#/components/schemas/SceneSummary'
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
